# kind that does not exist
# expect: StudyError: kind
# schema: invalid
kind: modall
title: Unknown kind
pump: ../../studies/pumps/baseline.yaml
