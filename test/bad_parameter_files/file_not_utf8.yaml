# expect: <file>
# reason: not UTF-8
# Latin-1 text: not a YAML stream.
buoy_mooring:
  ros__parameters:
    world_frame: wélt
