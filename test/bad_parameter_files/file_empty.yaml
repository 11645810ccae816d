# expect: <file>
# reason: empty file
# Only comments: an empty parameter file.
