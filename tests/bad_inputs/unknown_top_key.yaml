# misspelt top-level key
# expect: StudyError: reproduce
# schema: invalid
kind: modal
title: Typo
reproduce: Table 2
pump: ../../studies/pumps/baseline.yaml
