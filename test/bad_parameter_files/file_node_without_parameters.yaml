# expect: <file>
# reason: holds no parameters
# The node key without anything under it.
buoy_mooring:
other_node:
  ros__parameters: {a: 1}
