# the study is a list, not a mapping
# expect: StudyError: (document)
# schema: invalid
- kind: modal
- title: A list
