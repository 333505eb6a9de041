# the pump path names a text file that is not YAML of a pump (its contents are never echoed)
# expect: StudyError: pump
# schema: valid
kind: modal
title: Pump is /etc/passwd
pump: /etc/passwd
