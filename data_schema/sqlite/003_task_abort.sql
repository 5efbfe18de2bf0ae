-- Heritage study database, schema version 3.
-- A task aborted by the experimenter (Session::abort_task).

-- The experimenter aborted one task of a session with a reason: its running
-- trial (if any, aborted_trial_id) is a trial row with status 'aborted', its
-- remaining trials are not run (their cells stay missing in exports and the
-- analysis), its questionnaires are not asked, and the session went on with
-- the next task of the within order. Written in one transaction with its
-- audit row (action task_aborted) and the session's transition.
CREATE TABLE task_abort (
  session_id        INTEGER NOT NULL REFERENCES session(id),
  task              TEXT NOT NULL,             -- protocol task id
  reason            TEXT NOT NULL CHECK (length(reason) > 0),
  aborted_trial_id  INTEGER REFERENCES trial(id),
  at_utc            TEXT NOT NULL,
  PRIMARY KEY (session_id, task)
) WITHOUT ROWID;

-- A fact of the run, like the audit log: never changed, never removed.
CREATE TRIGGER task_abort_no_update BEFORE UPDATE ON task_abort
BEGIN SELECT RAISE(ABORT, 'task_abort is append-only'); END;
CREATE TRIGGER task_abort_no_delete BEFORE DELETE ON task_abort
BEGIN SELECT RAISE(ABORT, 'task_abort is append-only'); END;
