-- Schema version 3 -> 4: each attempt records the engine arithmetic revision
-- that ran it (engine/arithmetic.hpp). Attempts of an older database have
-- none recorded (NULL); their checkpoints say revision 1.
ALTER TABLE runs ADD COLUMN arithmetic_revision INTEGER;
