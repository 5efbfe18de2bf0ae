-- Heritage study database, schema version 4.
-- The row chain (every primary row bound into one SHA-256 hash chain when it
-- is committed) and the device and driver versions a session ran with.

-- One entry per row written or changed, in commit order: the table, the
-- row's key as text, its canonical record and the chain head after it
-- (study/store/row_chain.hpp gives the exact encoding). A row that changes
-- is chained again; its latest entry matches the row as stored. Upgrading
-- an older database chains the rows it has, in this migration's transaction
-- (migrations.cpp), and says so in the audit log.
CREATE TABLE row_chain (
  seq         INTEGER PRIMARY KEY,
  table_name  TEXT NOT NULL,
  row_key     TEXT NOT NULL,
  record      BLOB NOT NULL,
  head        TEXT NOT NULL
);
CREATE TRIGGER row_chain_no_update BEFORE UPDATE ON row_chain
BEGIN SELECT RAISE(ABORT, 'row_chain is append-only'); END;
CREATE TRIGGER row_chain_no_delete BEFORE DELETE ON row_chain
BEGIN SELECT RAISE(ABORT, 'row_chain is append-only'); END;

-- What a session ran with, recorded by the session app each time it starts
-- or resumes the session: the Heritage build, the haptic device and its
-- OpenHaptics version, the OpenXR runtime and the GL renderer ('' for a part
-- the session does not use, e.g. no headset).
CREATE TABLE session_environment (
  id                   INTEGER PRIMARY KEY,
  session_id           INTEGER NOT NULL REFERENCES session(id),
  recorded_utc         TEXT NOT NULL,
  heritage_version     TEXT NOT NULL,
  git_commit           TEXT NOT NULL,
  haptic_device        TEXT NOT NULL,
  openhaptics_version  TEXT NOT NULL,
  xr_runtime           TEXT NOT NULL,
  gl_renderer          TEXT NOT NULL,
  gl_version           TEXT NOT NULL
);
CREATE TRIGGER session_environment_no_update BEFORE UPDATE ON session_environment
BEGIN SELECT RAISE(ABORT, 'session_environment is append-only'); END;
CREATE TRIGGER session_environment_no_delete BEFORE DELETE ON session_environment
BEGIN SELECT RAISE(ABORT, 'session_environment is append-only'); END;
