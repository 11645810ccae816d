# expect: <file>
# reason: no mapping at top level
# A YAML list instead of a mapping.
- buoy_mooring
- ros__parameters
