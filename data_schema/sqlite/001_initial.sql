-- Heritage study database, schema version 1.
-- Participants are random codes with gender and age only: there is no column
-- for a name, e-mail or any other personal identifier, by design.
-- Timestamps are ISO 8601 UTC text from the caller's clock (a virtual clock in
-- simulated studies, so the same seed gives the same rows).

CREATE TABLE study (
  id            INTEGER PRIMARY KEY CHECK (id = 1),   -- one study per database
  protocol_id   TEXT NOT NULL,
  title         TEXT NOT NULL,
  seed          INTEGER NOT NULL,
  created_utc   TEXT NOT NULL,
  tool_version  TEXT NOT NULL
);

-- The exact protocol JSON the study was initialised with.
CREATE TABLE protocol_snapshot (
  id          INTEGER PRIMARY KEY,
  sha256      TEXT NOT NULL UNIQUE,
  source_path TEXT NOT NULL,
  json        TEXT NOT NULL,
  loaded_utc  TEXT NOT NULL
);

CREATE TABLE participant (
  id            INTEGER PRIMARY KEY,
  code          TEXT NOT NULL UNIQUE,          -- random, non-sequential
  gender        TEXT NOT NULL CHECK (gender IN ('F', 'M', 'X')),
  age_years     INTEGER CHECK (age_years IS NULL OR (age_years >= 0 AND age_years <= 130)),
  simulated     INTEGER NOT NULL DEFAULT 0 CHECK (simulated IN (0, 1)),
  enrolled_utc  TEXT NOT NULL
);

-- The allocation sequence, generated whole at `study init` and sealed: no
-- command reveals a row until participant_id is set at enrollment.
CREATE TABLE allocation (
  slot              INTEGER PRIMARY KEY,
  stratum           TEXT NOT NULL,
  stratum_position  INTEGER NOT NULL,
  block_index       INTEGER NOT NULL,
  block_size        INTEGER NOT NULL,
  arm               TEXT NOT NULL,              -- JSON object: between factor -> level
  sub_arm           TEXT,                       -- override name, e.g. blinn_phong_ablation
  within_order      TEXT NOT NULL,              -- JSON array of within levels, in order
  participant_id    INTEGER UNIQUE REFERENCES participant(id),
  revealed_utc      TEXT,
  UNIQUE (stratum, stratum_position)
);

CREATE TABLE session (
  id              INTEGER PRIMARY KEY,
  participant_id  INTEGER NOT NULL UNIQUE REFERENCES participant(id),
  state           TEXT NOT NULL CHECK (state IN ('created', 'task', 'questionnaires', 'complete', 'withdrawn', 'aborted')),
  step_index      INTEGER NOT NULL DEFAULT 0,  -- index into the participant's task order
  created_utc     TEXT NOT NULL,
  updated_utc     TEXT NOT NULL
);

CREATE TABLE session_transition (
  id          INTEGER PRIMARY KEY,
  session_id  INTEGER NOT NULL REFERENCES session(id),
  from_state  TEXT NOT NULL,
  to_state    TEXT NOT NULL,
  step_index  INTEGER NOT NULL,
  at_utc      TEXT NOT NULL,
  note        TEXT
);

CREATE TABLE withdrawal (
  id              INTEGER PRIMARY KEY,
  participant_id  INTEGER NOT NULL REFERENCES participant(id),
  reason          TEXT NOT NULL,
  at_utc          TEXT NOT NULL
);

CREATE TABLE trial (
  id              INTEGER PRIMARY KEY,
  session_id      INTEGER NOT NULL REFERENCES session(id),
  task            TEXT NOT NULL,               -- protocol task id
  within_level    TEXT NOT NULL,               -- e.g. ceramic | embroidery
  trial_index     INTEGER NOT NULL,            -- 0-based within the task
  attempt         INTEGER NOT NULL DEFAULT 1,  -- > 1 after an interrupted attempt is rerun
  practice        INTEGER NOT NULL DEFAULT 0 CHECK (practice IN (0, 1)),
  status          TEXT NOT NULL CHECK (status IN ('running', 'completed', 'interrupted', 'aborted')),
  condition_json  TEXT NOT NULL,               -- the exact condition: arm, shader, parameters
  started_utc     TEXT NOT NULL,
  ended_utc       TEXT,
  UNIQUE (session_id, task, trial_index, attempt)
);

CREATE TABLE trial_metric (
  trial_id  INTEGER NOT NULL REFERENCES trial(id),
  name      TEXT NOT NULL,                     -- e.g. tct_s, error_rate_percent
  value     REAL NOT NULL,
  unit      TEXT NOT NULL,
  PRIMARY KEY (trial_id, name)
) WITHOUT ROWID;

CREATE TABLE questionnaire_response (
  id            INTEGER PRIMARY KEY,
  session_id    INTEGER NOT NULL REFERENCES session(id),
  instrument    TEXT NOT NULL,                 -- nasa_tlx | realism_likert7
  task          TEXT NOT NULL DEFAULT '',      -- '' for session-level instruments
  item          TEXT NOT NULL,                 -- e.g. mental, weight_mental, realism
  value         REAL NOT NULL,
  recorded_utc  TEXT NOT NULL,
  UNIQUE (session_id, instrument, task, item)
);

CREATE TABLE event (
  id        INTEGER PRIMARY KEY,
  trial_id  INTEGER NOT NULL REFERENCES trial(id),
  t_s       REAL NOT NULL,                     -- trial time [s]
  kind      TEXT NOT NULL,                     -- contact_begin, puncture, stitch_completed, ...
  data_json TEXT NOT NULL DEFAULT '{}'
);
CREATE INDEX event_by_trial ON event (trial_id, t_s);

-- Telemetry in chunks: `data` holds sample_count little-endian records in
-- the named format. Dropped samples are counted, never hidden.
CREATE TABLE telemetry_chunk (
  id             INTEGER PRIMARY KEY,
  trial_id       INTEGER NOT NULL REFERENCES trial(id),
  chunk_index    INTEGER NOT NULL,
  t0_s           REAL NOT NULL,
  rate_Hz        REAL NOT NULL,
  sample_count   INTEGER NOT NULL,
  dropped_count  INTEGER NOT NULL DEFAULT 0,
  format         TEXT NOT NULL,
  data           BLOB NOT NULL,
  UNIQUE (trial_id, chunk_index)
);

-- Corrections never overwrite: they are appended here (and audited).
CREATE TABLE correction (
  id          INTEGER PRIMARY KEY,
  table_name  TEXT NOT NULL,
  row_key     TEXT NOT NULL,
  column_name TEXT NOT NULL,
  old_value   TEXT,
  new_value   TEXT,
  reason      TEXT NOT NULL,
  at_utc      TEXT NOT NULL
);

-- Append-only audit log: each row carries the SHA-256 of the previous row's
-- hash and its own content (see study/store/audit.hpp for the exact form).
CREATE TABLE audit_log (
  seq           INTEGER PRIMARY KEY,
  at_utc        TEXT NOT NULL,
  actor         TEXT NOT NULL,
  action        TEXT NOT NULL,
  subject       TEXT NOT NULL DEFAULT '',
  details_json  TEXT NOT NULL DEFAULT '{}',
  prev_hash     TEXT NOT NULL,
  hash          TEXT NOT NULL UNIQUE
);
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN SELECT RAISE(ABORT, 'audit_log is append-only'); END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN SELECT RAISE(ABORT, 'audit_log is append-only'); END;
