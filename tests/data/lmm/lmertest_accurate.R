# Shared by make_reference.R and tests/analysis/models/lmm_r_crosscheck_test.cpp.
# The reference fits run BOBYQA to tight tolerances (lme4's defaults stop at
# nloptr's xtol_rel = 1e-4, which leaves theta good to about 1e-5), and
# lmerTest's derivatives of the deviance and of vcov(beta) over (theta, sigma)
# are recomputed with numDeriv's Richardson method at steps
# 1e-3 * |x| + 1e-3 (d = eps = 1e-3, zero.tol = 1; heritage uses the same):
# lmerTest's defaults (1e-4 * |x|) are too small for a small theta, where
# rounding in the deviance leaves percent-level errors in its Hessian. The
# values of the default fit and of lmerTest's default derivatives are kept
# under "lmerTest_default" to report how far they are from these.
tight <- lmerControl(optimizer = "nloptwrap", optCtrl = list(xtol_abs = 1e-10, ftol_abs = 1e-12, xtol_rel = 0))
steps <- list(d = 1e-3, eps = 1e-3, zero.tol = 1)
accurate_derivatives <- function(m) {
  devfun <- as.function(m)
  reml <- getME(m, "is_REML")
  varpar <- unname(c(m@theta, m@sigma))
  h <- numDeriv::hessian(func = lmerTest:::devfun_vp, x = varpar, devfun = devfun, reml = reml, method.args = steps)
  e <- eigen(h, symmetric = TRUE)
  pos <- e$values > 1e-8
  m@vcov_varpar <- 2 * e$vectors[, pos, drop = FALSE] %*% diag(1 / e$values[pos], nrow = sum(pos)) %*%
    t(e$vectors[, pos, drop = FALSE])
  J <- numDeriv::jacobian(func = lmerTest:::get_covbeta, x = varpar, devfun = devfun, method.args = steps)
  m@Jac_list <- lapply(seq_len(ncol(J)), function(i) array(J[, i], dim = rep(length(m@beta), 2)))
  m
}
