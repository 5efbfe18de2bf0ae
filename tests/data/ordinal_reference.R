# Writes tests/data/wine.csv (ordinal::wine, unchanged but for the column
# order) and tests/data/ordinal_reference.json: R's ordinal::clm (logit and
# probit) and ordinal::clmm (Laplace) fits of the wine data, the reference
# values tests/analysis/models/ordinal_test.cpp compares against.
# Run from the repository root: Rscript tests/data/ordinal_reference.R
suppressPackageStartupMessages({ library(ordinal); library(jsonlite) })
data(wine, package = "ordinal")
write.csv(data.frame(judge = wine$judge, bottle = wine$bottle, temp = wine$temp,
                     contact = wine$contact, rating = as.integer(as.character(wine$rating)),
                     response = wine$response),
          "tests/data/wine.csv", row.names = FALSE, quote = FALSE)

fit_json <- function(fit, mixed) {
  co <- summary(fit)$coefficients
  nth <- length(fit$alpha)
  th <- co[seq_len(nth), , drop = FALSE]
  be <- co[-seq_len(nth), , drop = FALSE]
  rows <- function(tab, stat) lapply(seq_len(nrow(tab)), function(i) {
    r <- list(term = rownames(tab)[i], estimate = tab[i, 1], se = tab[i, 2])
    if (stat) { r$z <- tab[i, 3]; r$p <- tab[i, 4] }
    r
  })
  out <- list(thresholds = rows(th, FALSE), fixed = rows(be, TRUE),
              loglik = as.numeric(logLik(fit)), aic = AIC(fit),
              niter = fit$niter, max_grad = max(abs(fit$gradient)))
  if (mixed) {
    vc <- VarCorr(fit)[[1]]
    out$random <- list(list(group = "judge", term = "(Intercept)",
                            variance = as.numeric(vc), sd = sqrt(as.numeric(vc))))
  }
  out
}

ref <- list(
  source = "R ordinal package, data(wine); this script",
  r_version = R.version.string,
  ordinal_version = as.character(packageVersion("ordinal")),
  clm_logit = fit_json(clm(rating ~ temp + contact, data = wine, link = "logit"), FALSE),
  clm_probit = fit_json(clm(rating ~ temp + contact, data = wine, link = "probit"), FALSE),
  clmm_logit = fit_json(clmm(rating ~ temp + contact + (1 | judge), data = wine, link = "logit"), TRUE),
  clmm_probit = fit_json(clmm(rating ~ temp + contact + (1 | judge), data = wine, link = "probit"), TRUE),
  # clmm's default inner tolerance (gradTol = 1e-4 on the conditional modes)
  # leaves its Laplace log-likelihood about 1e-6 from the exact one; with the
  # modes converged (gradTol = 1e-12) the value is the one heritage computes.
  clmm_tight_inner_loglik = sapply(c(logit = "logit", probit = "probit"), function(link)
    suppressWarnings(clmm(rating ~ temp + contact + (1 | judge), data = wine, link = link,
                          control = clmm.control(gradTol = 1e-12, rel.tol = 1e-14, x.tol = 1e-14,
                                                 eval.max = 5000, iter.max = 5000)))$logLik, simplify = FALSE)
)
writeLines(toJSON(ref, auto_unbox = TRUE, digits = NA, pretty = TRUE), "tests/data/ordinal_reference.json")
