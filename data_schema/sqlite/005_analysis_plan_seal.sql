-- Heritage study database, schema version 5.
-- The seal of the protocol's analysis plan (issue 17 item 4): one row per
-- protocol snapshot that declares an "analysis_plan", holding the SHA-256 of
-- the plan's canonical text (compact JSON, keys sorted; study/protocol/
-- analysis_plan.hpp) as `study init` computed it. The row is chained (row
-- chain), and `study verify` checks that the snapshot's plan still hashes to
-- it. Upgrading an older database seals the plan its snapshot holds, in this
-- migration's transaction (migrations.cpp), and says so in the audit log.
CREATE TABLE analysis_plan_seal (
  snapshot_id  INTEGER PRIMARY KEY REFERENCES protocol_snapshot(id),
  sha256       TEXT NOT NULL,
  sealed_utc   TEXT NOT NULL
);
CREATE TRIGGER analysis_plan_seal_no_update BEFORE UPDATE ON analysis_plan_seal
BEGIN SELECT RAISE(ABORT, 'analysis_plan_seal is append-only'); END;
CREATE TRIGGER analysis_plan_seal_no_delete BEFORE DELETE ON analysis_plan_seal
BEGIN SELECT RAISE(ABORT, 'analysis_plan_seal is append-only'); END;
