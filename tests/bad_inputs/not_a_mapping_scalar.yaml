# the study is a plain string
# expect: StudyError: (document)
# schema: invalid
just some text, not a study
