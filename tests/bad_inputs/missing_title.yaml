# required key title missing
# expect: StudyError: title
# schema: invalid
kind: modal
pump: ../../studies/pumps/baseline.yaml
