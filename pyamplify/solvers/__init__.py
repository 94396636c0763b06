"""AMPL-protocol solver programs backed by the solvers shipped in the casadi wheel."""
