# duplicate key (PyYAML would silently keep the last one)
# expect: StudyError: (document)
# schema: unparsable
kind: modal
title: First
title: Second
pump: ../../studies/pumps/baseline.yaml
