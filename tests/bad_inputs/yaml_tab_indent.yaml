# YAML syntax error (tab used for indentation)
# expect: StudyError: (document)
# schema: unparsable
kind: modal
title: Tabs
pump:
	mass: 1
