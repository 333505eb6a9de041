# the pump path names a folder
# expect: StudyError: pump
# schema: valid
kind: modal
title: Pump is a folder
pump: ../../studies/pumps
