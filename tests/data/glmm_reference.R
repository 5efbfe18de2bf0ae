# Writes cbpp.csv, grouseticks.csv, glmm_stitches.csv and glmm_reference.json:
# lme4::glmer fits (binomial logit, Laplace and nAGQ = 9; Poisson log) at tight
# BOBYQA tolerances, for tests/analysis/models/glmm_test.cpp.
# Run from tests/data: Rscript glmm_reference.R
suppressPackageStartupMessages({ library(lme4); library(jsonlite) })
data(cbpp, package = "lme4")
data(grouseticks, package = "lme4")
write.csv(cbpp, "cbpp.csv", row.names = FALSE, quote = FALSE)
gt <- grouseticks[, c("INDEX", "TICKS", "BROOD", "YEAR")]
write.csv(gt, "grouseticks.csv", row.names = FALSE, quote = FALSE)
# 120 participants x 20 stitches, a 0/1 outcome per stitch, two modes within.
set.seed(16)
np <- 120; ns <- 20
st <- expand.grid(stitch = seq_len(ns), participant = sprintf("p%03d", seq_len(np)))
st$mode <- ifelse(st$stitch %% 2 == 0, "haptic", "visual")
b <- rnorm(np, 0, 0.8)
eta <- -1 + 0.6 * (st$mode == "visual") + b[as.integer(factor(st$participant))]
st$miss <- rbinom(nrow(st), 1, plogis(eta))
st <- st[, c("participant", "stitch", "mode", "miss")]
write.csv(st, "glmm_stitches.csv", row.names = FALSE, quote = FALSE)

# tolPwrss: lme4 decomposes L at the weights of the PIRLS iterate before the last, so its
# default 1e-7 leaves the Laplace deviance about 5e-4 above the exact one (cbpp).
ctrl <- glmerControl(optimizer = "bobyqa", tolPwrss = 1e-13, optCtrl = list(rhobeg = 2e-3, rhoend = 1e-12, maxfun = 1e6))
one <- function(name, csv, formula, family, nagq, factors = character()) {
  d <- read.csv(csv)
  for (f in factors) d[[f]] <- factor(d[[f]])
  for (n in names(d)) if (is.character(d[[n]])) d[[n]] <- factor(d[[n]])
  m <- glmer(as.formula(formula), data = d, family = family, nAGQ = nagq, control = ctrl)
  cf <- summary(m)$coefficients
  vc <- as.data.frame(VarCorr(m))
  list(name = name, csv = csv, formula = formula, family = family$family, nagq = nagq,
       factors = I(factors),
       fixed = lapply(seq_len(nrow(cf)), function(i) list(term = rownames(cf)[i],
         estimate = cf[i, 1], se = cf[i, 2], z = cf[i, 3], p = cf[i, 4])),
       theta = I(unname(getME(m, "theta"))),
       random = lapply(seq_len(nrow(vc)), function(i) list(group = vc$grp[i], term = vc$var1[i],
         variance = vc$vcov[i], sd = vc$sdcor[i])),
       loglik = as.numeric(logLik(m)), aic = AIC(m), deviance = deviance(m))
}
cases <- list(
  one("cbpp_laplace", "cbpp.csv", "cbind(incidence, size - incidence) ~ period + (1|herd)", binomial(), 1, "period"),
  one("cbpp_agq9", "cbpp.csv", "cbind(incidence, size - incidence) ~ period + (1|herd)", binomial(), 9, "period"),
  one("grouseticks_poisson", "grouseticks.csv", "TICKS ~ YEAR + (1|BROOD)", poisson(), 1, "YEAR"),
  one("grouseticks_poisson_agq5", "grouseticks.csv", "TICKS ~ YEAR + (1|BROOD)", poisson(), 5, "YEAR"),
  one("stitches_laplace", "glmm_stitches.csv", "miss ~ mode + (1|participant)", binomial(), 1))
writeLines(toJSON(list(lme4 = as.character(packageVersion("lme4")), cases = cases),
                  auto_unbox = TRUE, digits = NA, pretty = TRUE), "glmm_reference.json")
