# an alias inside the node it names (a list that contains itself)
# expect: StudyError: (document)
# schema: unparsable
kind: modal
title: Recursive alias
pump: ../../studies/pumps/baseline.yaml
loop: &a [1, *a]
