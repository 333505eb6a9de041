# the pump path names an endless device (/dev/zero: never read)
# expect: StudyError: pump
# schema: valid
kind: modal
title: Pump is /dev/zero
pump: /dev/zero
