# pump file path that does not exist
# expect: StudyError: pump
# schema: valid
kind: modal
title: Missing pump
pump: pumps/does_not_exist.yaml
