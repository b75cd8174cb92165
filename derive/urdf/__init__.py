"""URDF in: `to_spec` converts a URDF's serial chain into a robot spec, `tree` reads it (urdf_parser_py, the
`urdf` extra), `check` compares the result with Pinocchio (the `compare` extra). docs/urdf.md."""
