# Writes the lmm test data (CSV) and R's reference values (JSON) that
# tests/analysis/models/lmm_reference_test.cpp compares with:
#   Rscript tests/data/lmm/make_reference.R tests/data/lmm
# lme4 1.1-31, lmerTest 3.1-3, pbkrtest 0.5.2 (R 4.2) made the committed files.
suppressPackageStartupMessages({ library(lmerTest); library(pbkrtest); library(jsonlite) })
args <- commandArgs(trailingOnly = TRUE)
out <- if (length(args)) args[1] else "."

write.csv(lme4::sleepstudy, file.path(out, "sleepstudy.csv"), row.names = FALSE)
write.csv(lmerTest::carrots, file.path(out, "carrots.csv"), row.names = FALSE)
write.csv(lmerTest::ham, file.path(out, "ham.csv"), row.names = FALSE)

# Each case: the data, the formula, the columns read as factors, REML or ML.
cases <- list(
  list(name = "sleepstudy", data = "sleepstudy.csv", formula = "Reaction ~ Days + (Days | Subject)", factors = character(0)),
  list(name = "sleepstudy_uncorrelated", data = "sleepstudy.csv", formula = "Reaction ~ Days + (Days || Subject)", factors = character(0)),
  list(name = "sleepstudy_ml", data = "sleepstudy.csv", formula = "Reaction ~ Days + (Days | Subject)", factors = character(0), reml = FALSE),
  list(name = "carrots_sas", data = "carrots.csv", formula = "Preference ~ sens2 * Frequency * Income + (1 + sens2 | Consumer)",
       factors = c("Frequency", "Income")),
  list(name = "carrots_homesize", data = "carrots.csv", formula = "Preference ~ 0 + sens2 + Homesize + (1 + sens2 | Consumer)",
       factors = c("Homesize")),
  list(name = "carrots_product", data = "carrots.csv", formula = "Preference ~ sens2 * Homesize * sens1 + (1 | Product)",
       factors = c("Homesize")),
  list(name = "ham_age", data = "ham.csv", formula = "Informed.liking ~ Product * Age + (1 | Consumer)",
       factors = c("Product")),
  list(name = "ham_crossed", data = "ham.csv",
       formula = "Informed.liking ~ Product * Information + (1 | Consumer) + (1 | Product:Consumer)",
       factors = c("Product", "Information", "Consumer"))
)

num <- function(x) unname(as.numeric(x))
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
run <- function(cs) {
  d <- read.csv(file.path(out, cs$data))
  for (f in cs$factors) d[[f]] <- factor(d[[f]])
  reml <- if (is.null(cs$reml)) TRUE else cs$reml
  m0 <- lmer(as.formula(cs$formula), data = d, REML = reml)
  co0 <- summary(m0)$coefficients
  a0 <- anova(m0, type = 3)
  default <- list(loglik = num(logLik(m0)), estimate = num(co0[, "Estimate"]), se = num(co0[, "Std. Error"]),
                  df = num(co0[, "df"]), anova_df2 = num(a0[, "DenDF"]), anova_F = num(a0[, "F value"]))
  m <- accurate_derivatives(lmer(as.formula(cs$formula), data = d, REML = reml, control = tight))
  res <- list(lmerTest_default = default, name = cs$name, data = cs$data, formula = cs$formula, factors = cs$factors, reml = reml,
              loglik = num(logLik(m)), aic = num(AIC(m)), sigma = num(sigma(m)), theta = num(getME(m, "theta")))
  vc <- as.data.frame(VarCorr(m))
  res$random <- lapply(seq_len(nrow(vc)), function(i) list(group = vc$grp[i], var1 = vc$var1[i],
                                                           var2 = if (is.na(vc$var2[i])) "" else vc$var2[i],
                                                           vcov = vc$vcov[i], sdcor = vc$sdcor[i]))
  for (ddf in c("Satterthwaite", if (reml) "Kenward-Roger")) {
    co <- summary(m, ddf = ddf)$coefficients
    key <- if (ddf == "Satterthwaite") "satterthwaite" else "kenward_roger"
    res[[key]] <- list(
      fixed = lapply(seq_len(nrow(co)), function(i) list(term = rownames(co)[i], estimate = co[i, "Estimate"],
                                                       se = co[i, "Std. Error"], df = co[i, "df"], t = co[i, "t value"],
                                                       p = co[i, "Pr(>|t|)"])))
    a <- anova(m, type = 3, ddf = ddf)
    res[[key]]$anova <- lapply(seq_len(nrow(a)), function(i) list(effect = rownames(a)[i], df1 = a[i, "NumDF"],
                                                                 df2 = a[i, "DenDF"], F = a[i, "F value"],
                                                                 p = a[i, "Pr(>F)"]))
  }
  res
}
ref <- lapply(cases, run)
writeLines(toJSON(ref, auto_unbox = TRUE, digits = NA, pretty = TRUE), file.path(out, "reference.json"))
