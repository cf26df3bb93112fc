# Run `hexafz check` from other repositories' pre-commit configuration:
#   - repo: https://github.com/hexafz/hexafz
#     rev: v0.1.0
#     hooks:
#       - id: hexafz-check
# Each staged .fz file is passed on the command line; a rule, input or output file of the
# three-file layout brings its siblings with it.
- id: hexafz-check
  name: hexafz check
  description: Check .fz fuzzy controllers (syntax, names, sets, rule base).
  entry: hexafz check
  language: python
  files: \.fz$
  pass_filenames: true
  require_serial: false
