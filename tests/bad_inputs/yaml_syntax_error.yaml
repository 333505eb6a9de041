# YAML syntax error (unclosed flow sequence)
# expect: StudyError: (document)
# schema: unparsable
kind: modal
title: [unclosed
pump: ../../studies/pumps/baseline.yaml
