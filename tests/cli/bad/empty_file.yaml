# An empty case file (only these comments).
# expect: the case file is empty
# expect: empty_file.yaml
