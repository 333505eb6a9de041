# title is a number
# expect: StudyError: title
# schema: invalid
kind: modal
title: 42
pump: ../../studies/pumps/baseline.yaml
