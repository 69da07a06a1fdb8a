"""Physics-free linear algebra: the bounded tridiagonal problem of the
internal-stress projection."""
