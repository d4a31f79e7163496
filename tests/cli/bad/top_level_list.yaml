# A list at the top level instead of a mapping of keys.
# expect: expected a mapping of keys
# expect: got a list
# expect: top_level_list.yaml:5
- model: 3dof
- flowfield: {type: uniform}
