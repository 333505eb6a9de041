# pump is a number
# expect: StudyError: pump
# schema: invalid
kind: modal
title: Pump number
pump: 12
