# the pump path names a character device (/dev/null)
# expect: StudyError: pump
# schema: valid
kind: modal
title: Pump is /dev/null
pump: /dev/null
