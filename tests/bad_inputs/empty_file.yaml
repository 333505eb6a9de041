# an empty file (parses to nothing)
# expect: StudyError: (document)
# schema: invalid
