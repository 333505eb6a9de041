# a key holding a newline (escaped, so that the message stays one line)
# expect: StudyError: bad\nkey
# schema: invalid
kind: modal
title: Key with a newline
pump: ../../studies/pumps/baseline.yaml
"bad\nkey": 1
