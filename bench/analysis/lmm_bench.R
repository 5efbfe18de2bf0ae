# R's side of bench/analysis/lmm_bench.cpp: times lme4/lmerTest/pbkrtest on
# the CSV files the benchmark writes, the same models, excluding read.csv.
#   Rscript bench/analysis/lmm_bench.R trials.csv big.csv
# Prints "name,seconds" lines (the median of the repetitions).
suppressPackageStartupMessages({ library(lmerTest); library(pbkrtest) })
args <- commandArgs(trailingOnly = TRUE)
tr <- read.csv(args[1]); tr$mode <- factor(tr$mode); tr$task <- factor(tr$task)
big <- read.csv(args[2])
f <- log_tct_s ~ mode * task + (task | participant)
time_it <- function(expr, reps) {
  t <- sapply(seq_len(reps), function(i) system.time(eval.parent(substitute(expr)))[["elapsed"]])
  median(t)
}
cat(sprintf("lmm_satterthwaite,%.6f\n", time_it({
  m <- lmer(f, data = tr); s <- summary(m); a <- anova(m, type = 3) }, 5)))
cat(sprintf("lmm_kenward_roger,%.6f\n", time_it({
  m <- lmer(f, data = tr); s <- summary(m, ddf = "Kenward-Roger"); a <- anova(m, type = 3, ddf = "Kenward-Roger") }, 1)))
cat(sprintf("lmm_1e5_fit,%.6f\n", time_it({ m <- lme4::lmer(y ~ x + (x | participant), data = big) }, 3)))
