# required key kind missing
# expect: StudyError: kind
# schema: invalid
title: No kind
pump: ../../studies/pumps/baseline.yaml
