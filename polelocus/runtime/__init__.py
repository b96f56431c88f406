"""How work runs: one executor interface (serial, a local process pool, a Dask cluster) with
worker set-up, thread limits and progress callbacks in one place, and the persistent
evaluation store of a study folder (SQLite)."""
