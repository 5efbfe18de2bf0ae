-- Heritage study database, schema version 2.
-- A declined practice trial, and the NASA-TLX pair presentation stored with
-- the weighted response.

-- The participant declined a task's practice trial (trial_index 0 of a task
-- whose protocol has one): that trial is not offered again, also after a
-- resume. A practice trial that was run is a trial row with practice = 1.
CREATE TABLE practice_skip (
  session_id  INTEGER NOT NULL REFERENCES session(id),
  task        TEXT NOT NULL,                   -- protocol task id
  at_utc      TEXT NOT NULL,
  PRIMARY KEY (session_id, task)
) WITHOUT ROWID;

-- The 15 pairwise comparisons of one weighted NASA-TLX response, in the
-- order shown (position 1..15): the pair (index into the canonical pair
-- order, see study/questionnaire/nasa_tlx.hpp), the dimension on each side
-- and the one chosen. Written in the response's transaction and audited
-- (action tlx_presentation).
CREATE TABLE tlx_presentation (
  session_id  INTEGER NOT NULL REFERENCES session(id),
  task        TEXT NOT NULL,
  position    INTEGER NOT NULL CHECK (position BETWEEN 1 AND 15),
  pair_index  INTEGER NOT NULL CHECK (pair_index BETWEEN 0 AND 14),
  left_item   TEXT NOT NULL,                   -- e.g. mental
  right_item  TEXT NOT NULL,
  chosen      TEXT NOT NULL CHECK (chosen = left_item OR chosen = right_item),
  order_seed  TEXT NOT NULL,                   -- decimal uint64
  PRIMARY KEY (session_id, task, position),
  UNIQUE (session_id, task, pair_index)
) WITHOUT ROWID;

-- Both are facts of the run, like the audit log: never changed, never removed.
CREATE TRIGGER practice_skip_no_update BEFORE UPDATE ON practice_skip
BEGIN SELECT RAISE(ABORT, 'practice_skip is append-only'); END;
CREATE TRIGGER practice_skip_no_delete BEFORE DELETE ON practice_skip
BEGIN SELECT RAISE(ABORT, 'practice_skip is append-only'); END;
CREATE TRIGGER tlx_presentation_no_update BEFORE UPDATE ON tlx_presentation
BEGIN SELECT RAISE(ABORT, 'tlx_presentation is append-only'); END;
CREATE TRIGGER tlx_presentation_no_delete BEFORE DELETE ON tlx_presentation
BEGIN SELECT RAISE(ABORT, 'tlx_presentation is append-only'); END;
