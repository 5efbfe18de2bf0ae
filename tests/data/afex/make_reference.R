# Writes the public data sets the general-design ANOVA tests read, and the
# afex reference values they compare with, so that the tests need no R:
#   obk_long.csv              afex::obk.long (O'Brien & Kaiser 1985, long form)
#   obk_long_incomplete.csv   the same without the row id 1, phase pre, hour 3
#                             (subject 1 misses a within cell and is excluded)
#   obrien_kaiser_long.csv    car's OBrienKaiser (carData), reshaped to long form
#   reference.json            afex::aov_ez / car::Anova results for each case
# Run from the repository root:  Rscript tests/data/afex/make_reference.R
# With --case CSV DV ID BETWEEN WITHIN TYPE [OBSERVED] (factor lists
# comma-separated, "-" for none) it prints the same JSON for one design
# instead; tests/analysis/r_crosscheck_test.cpp runs it on random designs.
# Needs R with afex, car and jsonlite (Debian: r-cran-afex r-cran-car r-cran-jsonlite).
suppressPackageStartupMessages({ library(afex); library(car); library(jsonlite) })
out_dir <- "tests/data/afex"

one_case <- function(name, csv, dv, id, between, within, type, observed = character(0)) {
  d <- read.csv(csv, colClasses = "character")
  d[[dv]] <- as.numeric(d[[dv]])
  fit <- suppressWarnings(suppressMessages(aov_ez(id = id, dv = dv, data = d, between = if (length(between)) between,
                                                  within = if (length(within)) within,
                                                  type = type, fun_aggregate = mean)))
  a <- anova(fit, es = c("pes", "ges"), correction = "none", observed = if (length(observed)) observed else NULL)
  if (inherits(fit$Anova, "Anova.mlm")) {
    s <- summary(fit$Anova, multivariate = FALSE)
    u <- s$univariate.tests
    adj <- s$pval.adjustments
    sph <- s$sphericity.tests
  } else {  # no within factor: car::Anova of the lm, one residual
    tab <- fit$Anova
    u <- cbind(tab[, c("Sum Sq", "Df")], `Error SS` = tab["Residuals", "Sum Sq"], `den Df` = tab["Residuals", "Df"],
               tab[, c("F value", "Pr(>F)")])
    colnames(u)[2] <- "num Df"
    u <- u[rownames(u) != "Residuals", ]
    adj <- NULL
    sph <- NULL
  }
  effects <- lapply(setdiff(rownames(u), "(Intercept)"), function(r) {
    e <- list(effect = r, ss = u[r, "Sum Sq"], df1 = u[r, "num Df"], error_ss = u[r, "Error SS"], df2 = u[r, "den Df"],
              F = u[r, "F value"], p = u[r, "Pr(>F)"], pes = a[r, "pes"], ges = a[r, "ges"])
    if (!is.null(adj) && r %in% rownames(adj)) {
      e$gg_eps <- adj[r, "GG eps"]; e$gg_p <- adj[r, "Pr(>F[GG])"]
      e$hf_eps_uncapped <- adj[r, "HF eps"]; e$hf_eps <- min(1, adj[r, "HF eps"]); e$hf_p <- adj[r, "Pr(>F[HF])"]
    }
    e
  })
  sphericity <- if (is.null(sph) || nrow(sph) == 0) list() else
    lapply(rownames(sph), function(r) list(effect = r, W = sph[r, "Test statistic"], p = sph[r, "p-value"]))
  list(name = name, csv = basename(csv), dv = dv, subject = id, between = as.list(between), within = as.list(within), type = type,
       observed = as.list(observed), excluded = as.list(as.character(attr(fit, "incomplete_cases"))),
       effects = effects, sphericity = sphericity)
}

to_json <- function(x) toJSON(x, auto_unbox = TRUE, digits = I(17), pretty = TRUE, null = "null")
factor_list <- function(s) if (s == "-") character(0) else strsplit(s, ",")[[1]]

args <- commandArgs(trailingOnly = TRUE)
if (length(args) >= 1 && args[1] == "--case") {
  cat(to_json(one_case("case", args[2], args[3], args[4], factor_list(args[5]), factor_list(args[6]), as.numeric(args[7]),
                       if (length(args) >= 8) factor_list(args[8]) else character(0))), "\n")
  quit(status = 0)
}

data(obk.long, package = "afex")
obk <- obk.long[, c("id", "treatment", "gender", "age", "phase", "hour", "value")]
write.csv(obk, file.path(out_dir, "obk_long.csv"), row.names = FALSE, quote = FALSE)
incomplete <- obk[!(obk$id == "1" & obk$phase == "pre" & obk$hour == "3"), ]
write.csv(incomplete, file.path(out_dir, "obk_long_incomplete.csv"), row.names = FALSE, quote = FALSE)

data(OBrienKaiser, package = "carData")
ok <- OBrienKaiser
ok$subject <- sprintf("s%02d", seq_len(nrow(ok)))
long <- do.call(rbind, lapply(c("pre", "post", "fup"), function(ph) do.call(rbind, lapply(1:5, function(h)
  data.frame(subject = ok$subject, treatment = ok$treatment, gender = ok$gender, phase = ph, hour = h,
             score = ok[[paste0(ph, ".", h)]])))))
long <- long[order(long$subject, long$phase, long$hour), ]
write.csv(long, file.path(out_dir, "obrien_kaiser_long.csv"), row.names = FALSE, quote = FALSE)

cases <- list(
  one_case("obk_long_type3", file.path(out_dir, "obk_long.csv"), "value", "id", c("treatment", "gender"), c("phase", "hour"), 3),
  one_case("obk_long_type2", file.path(out_dir, "obk_long.csv"), "value", "id", c("treatment", "gender"), c("phase", "hour"), 2),
  one_case("obk_long_type3_observed_gender", file.path(out_dir, "obk_long.csv"), "value", "id", c("treatment", "gender"),
           c("phase", "hour"), 3, observed = "gender"),
  one_case("obk_long_incomplete_type3", file.path(out_dir, "obk_long_incomplete.csv"), "value", "id", c("treatment", "gender"),
           c("phase", "hour"), 3),
  one_case("obrien_kaiser_type3", file.path(out_dir, "obrien_kaiser_long.csv"), "score", "subject", c("treatment", "gender"),
           c("phase", "hour"), 3),
  one_case("obrien_kaiser_gender_type2", file.path(out_dir, "obrien_kaiser_long.csv"), "score", "subject", "gender", c("phase", "hour"), 2),
  one_case("obrien_kaiser_treatment_phase_averaged_type3", file.path(out_dir, "obrien_kaiser_long.csv"), "score", "subject", "treatment",
           "phase", 3),
  one_case("obrien_kaiser_within_only_type3", file.path(out_dir, "obrien_kaiser_long.csv"), "score", "subject", character(0),
           c("phase", "hour"), 3)
)
doc <- list(generated_by = "tests/data/afex/make_reference.R", R = R.version.string,
            afex = as.character(packageVersion("afex")), car = as.character(packageVersion("car")), cases = cases)
writeLines(to_json(doc), file.path(out_dir, "reference.json"))
