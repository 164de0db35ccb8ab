//! Musculotendon FMU glue.
