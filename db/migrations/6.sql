-- Schema version 5 -> 6: each attempt records the CPU seconds of the thread
-- that ran it beside its wall seconds. A job's wall time exceeds its CPU
-- time when more jobs run than there are cores, or beside other work, and the
-- study files' estimates are CPU hours. Attempts of an older database have
-- none recorded (NULL): their wall seconds stand for it.
ALTER TABLE runs ADD COLUMN cpu_s REAL;
