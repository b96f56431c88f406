"""The persistent evaluation store of a study folder: one SQLite file (stdlib ``sqlite3``).

A study evaluates hundreds of candidates (a finite-element run each, 1-5 s). Each finished
evaluation is written at once, as its own short transaction, so a study that is stopped
(Ctrl-C, ``kill -9``, a power cut) resumes where it stopped: the caller looks its keys up
with :meth:`Store.get_many` and computes only the missing ones.

Safety, in order of importance:

- **Durable writes.** The journal is a write-ahead log (``journal_mode=WAL``) with
  ``synchronous=FULL``: when :meth:`Store.put` returns, the record is on disk; a process
  killed right after loses nothing, and a process killed in the middle of a write leaves
  the file as it was before that write.
- **Several writers.** Two processes (two studies resumed at once, or a study and a
  helper) may write one store: a writer waits for the other's lock for up to
  ``busy_timeout`` seconds (30 by default) instead of failing. The first writer of a key
  wins (``INSERT OR IGNORE``); a second write of the same key changes nothing.
- **No silent reuse.** The store remembers the fingerprint of the study that claimed it
  (:meth:`Store.claim`); another study is refused. Each record holds the polelocus
  version that wrote it, and :meth:`Store.get` returns only records of the store's
  current version (the caller also puts the version in the key, so the two never meet);
  :meth:`Store.foreign_records` counts the others.
- **Foreign files are left alone.** A file that is not a polelocus store (not SQLite at
  all, or SQLite with tables but without this schema) is refused before anything is
  written to it. An empty file, or an SQLite file without any table, is made a new store
  (that is what another process that is creating the store at the same moment leaves).

Payloads are strict JSON (``allow_nan=False``): the caller hands JSON-safe dicts, with NaN
and infinities already turned into ``None`` (the views' payload functions do that); this
module sits at the bottom of the package and does no conversion.
"""

import dataclasses
import datetime
import json
import math
import sqlite3
from pathlib import Path

from polelocus.errors import ParameterError

__all__ = ["Record", "Store", "SCHEMA", "STATUSES"]

SCHEMA = "polelocus-store/1"
"""Schema tag written into the ``meta`` table; a file with another tag is refused."""

STATUSES = ("done", "failed")
"""The allowed values of a record's ``status``."""

_SQLITE_MAGIC = b"SQLite format 3\x00"

_CREATE = (
    "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE IF NOT EXISTS evaluations ("
    " key TEXT PRIMARY KEY,"
    " version TEXT NOT NULL,"
    " kind TEXT NOT NULL,"
    " status TEXT NOT NULL CHECK (status IN ('done', 'failed')),"
    " payload TEXT NOT NULL,"
    " reason TEXT,"
    " wall_time REAL,"
    " created TEXT NOT NULL)",
    "CREATE INDEX IF NOT EXISTS evaluations_kind ON evaluations (kind, status)",
)
_TABLES = {"meta", "evaluations"}
_COLUMNS = "key, version, status, payload, reason, wall_time, created, kind"


@dataclasses.dataclass(frozen=True)
class Record:
    """One stored evaluation.

    Attributes
    ----------
    key : str
        The caller's hash of what was evaluated (it includes the polelocus version).
    version : str
        The polelocus version that wrote the record.
    status : str
        ``"done"`` or ``"failed"``.
    payload : dict
        The caller's JSON payload (for a failed evaluation, whatever the caller kept).
    reason : str or None
        Why the evaluation failed; None when it is done.
    wall_time : float or None
        Seconds the evaluation took (kept apart from the payload, which must be
        reproducible).
    created : str
        When the record was written: UTC, ISO 8601 (``2026-01-31T12:00:00.123+00:00``).
    kind : str
        What was evaluated (e.g. ``"transient"``, ``"reference"``), for counting.
    """

    key: str
    version: str
    status: str
    payload: dict
    reason: str | None
    wall_time: float | None
    created: str
    kind: str


def _now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


def _record(row):
    key, version, status, payload, reason, wall_time, created, kind = row
    return Record(key=key, version=version, status=status, payload=json.loads(payload),
                  reason=reason, wall_time=wall_time, created=created, kind=kind)


def _text(name, value):
    if not isinstance(value, str) or not value:
        raise ValueError(f"Store: {name} must be a non-empty string, got {value!r}")
    return value


class Store:
    """The evaluation store of one study folder (a SQLite file).

    Parameters
    ----------
    path : str or os.PathLike
        The database file; created (with its tables) when it does not exist. Its folder
        must exist.
    version : str
        The polelocus version of this process: records are written with it, and only
        records written with it are returned by :meth:`get`, :meth:`get_many`,
        :meth:`records` and :meth:`counts`.
    busy_timeout : float, optional
        Seconds a write waits for another process's lock before giving up (default 30).

    Raises
    ------
    ParameterError
        (field ``output``) The folder does not exist, the file cannot be opened, or it is
        not a polelocus store (not SQLite, or SQLite without this schema); such a file is
        not modified.

    Notes
    -----
    Use it as a context manager, or call :meth:`close`. A store belongs to the process and
    thread that opened it (one SQLite connection); open one per process.
    """

    def __init__(self, path, version, *, busy_timeout=30.0):
        self.path = Path(path)
        self.version = _text("version", version)
        if not (isinstance(busy_timeout, (int, float)) and math.isfinite(busy_timeout)
                and busy_timeout > 0):
            raise ParameterError("output", f"store busy_timeout {busy_timeout!r}; "
                                           "allowed: a number of seconds > 0")
        if not self.path.parent.is_dir():
            raise ParameterError("output", f"{self.path.parent}: no such folder")
        self._refuse_if_not_sqlite()
        try:
            self._db = sqlite3.connect(self.path, timeout=float(busy_timeout),
                                       isolation_level=None)
        except sqlite3.Error as err:
            raise ParameterError("output", f"{self.path}: cannot be opened as a store "
                                           f"({err})") from None
        try:
            self._open()
        except BaseException:
            self._db.close()
            raise

    # ---- opening ---------------------------------------------------------------------

    def _not_a_store(self, why):
        return ParameterError("output", f"{self.path} is not a polelocus store ({why}); "
                                        "allowed: a store written by polelocus, or a new "
                                        "file name")

    def _refuse_if_not_sqlite(self):
        """Refuse a non-empty file without the SQLite header before SQLite touches it."""
        try:
            with open(self.path, "rb") as fh:
                head = fh.read(len(_SQLITE_MAGIC))
        except FileNotFoundError:
            return
        except OSError as err:
            raise ParameterError("output", f"{self.path}: cannot be read ({err})") from None
        if head and head != _SQLITE_MAGIC:
            raise self._not_a_store("not an SQLite file")

    def _tables(self):
        rows = self._db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")
        return {name for (name,) in rows}

    def _check_schema(self, tables):
        """Raise unless ``tables`` and the meta table are this store's (reads only)."""
        if not _TABLES <= tables:
            raise self._not_a_store("tables: " + (", ".join(sorted(tables)) or "none"))
        row = self._db.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
        if row is None or row[0] != SCHEMA:
            found = "none" if row is None else repr(row[0])
            raise self._not_a_store(f"schema {found}; this polelocus reads {SCHEMA!r}")

    def _open(self):
        db = self._db
        try:
            tables = self._tables()
            if tables:                          # an existing file: check before any write
                self._check_schema(tables)
            db.execute("PRAGMA journal_mode = WAL")
            db.execute("PRAGMA synchronous = FULL")
            if not tables:                      # a new store (another process may be
                db.execute("BEGIN IMMEDIATE")   # making it too: the lock orders the two)
                try:
                    tables = self._tables()
                    if tables and not _TABLES <= tables:
                        raise self._not_a_store("tables: " + ", ".join(sorted(tables)))
                    for sql in _CREATE:
                        db.execute(sql)
                    db.executemany("INSERT OR IGNORE INTO meta (key, value) VALUES (?, ?)",
                                   [("schema", SCHEMA), ("created_by", self.version),
                                    ("created", _now())])
                    self._check_schema(self._tables())
                    db.execute("COMMIT")
                except BaseException:
                    db.execute("ROLLBACK")
                    raise
        except sqlite3.DatabaseError as err:
            raise self._not_a_store(str(err)) from None

    # ---- life cycle ------------------------------------------------------------------

    def close(self):
        """Close the database connection (every write is already on disk)."""
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return f"Store({str(self.path)!r}, version={self.version!r})"

    # ---- meta ------------------------------------------------------------------------

    def _meta(self, key):
        row = self._db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return None if row is None else row[0]

    @property
    def created_by(self):
        """The polelocus version that created the store (str)."""
        return self._meta("created_by")

    @property
    def fingerprint(self):
        """The fingerprint of the study that claimed the store, or None (str)."""
        return self._meta("fingerprint")

    def claim(self, fingerprint, description):
        """Claim the store for a study, or check that it already belongs to it.

        Parameters
        ----------
        fingerprint : str
            A hash of the study definition.
        description : str
            A short human description of the study (its file name, say), quoted to the
            user when another study finds this store.

        Returns
        -------
        bool
            True if this call claimed a fresh store, False if the store already belonged
            to the same study.

        Raises
        ------
        ParameterError
            (field ``output``) The store holds another study; nothing is changed.
        """
        fingerprint = _text("fingerprint", fingerprint)
        description = _text("description", description)
        db = self._db
        db.execute("BEGIN IMMEDIATE")       # read then write: take the write lock first
        try:
            stored = self._meta("fingerprint")
            if stored is None:
                db.executemany("INSERT INTO meta (key, value) VALUES (?, ?)",
                               [("fingerprint", fingerprint), ("description", description)])
            elif stored != fingerprint:
                other = self._meta("description") or f"fingerprint {stored}"
                raise ParameterError(
                    "output", f"{self.path.parent} holds another study ({other}); use a "
                              "new folder or the same study file")
            db.execute("COMMIT")
        except BaseException:
            db.execute("ROLLBACK")
            raise
        return stored is None

    # ---- records ---------------------------------------------------------------------

    def put(self, key, status, payload, reason=None, wall_time=None, kind="evaluation"):
        """Write one evaluation, unless its key is already stored (first writer wins).

        Parameters
        ----------
        key : str
            The caller's hash of what was evaluated. It must include the polelocus
            version: a key already stored by another version is not overwritten, and
            :meth:`get` would not return it.
        status : {"done", "failed"}
        payload : dict
            JSON-safe: str keys; str, int, float (finite), bool, None, lists and dicts.
        reason : str, optional
            Why it failed; required when ``status`` is ``"failed"``.
        wall_time : float, optional
            Seconds the evaluation took (>= 0).
        kind : str, optional
            What was evaluated (``"transient"``, ``"reference"``, ...), for :meth:`counts`.

        Returns
        -------
        bool
            True if the record was new, False if the key was already stored (the stored
            record is kept unchanged).

        Raises
        ------
        ValueError
            A payload that is not strict JSON (NaN, infinity, objects that JSON does not
            know), an unknown status, a failure without reason, a negative wall time.

        Notes
        -----
        Each call is its own transaction: when it returns, the record is on disk.
        """
        key, kind = _text("key", key), _text("kind", kind)
        if status not in STATUSES:
            raise ValueError(f"Store.put({key!r}): status {status!r}; allowed: "
                             + ", ".join(STATUSES))
        if status == "failed" and not (isinstance(reason, str) and reason):
            raise ValueError(f"Store.put({key!r}): a failed evaluation needs a reason")
        if reason is not None and not isinstance(reason, str):
            raise ValueError(f"Store.put({key!r}): reason {reason!r}; allowed: a string")
        if wall_time is not None:
            if not (isinstance(wall_time, (int, float)) and math.isfinite(wall_time)
                    and wall_time >= 0):
                raise ValueError(f"Store.put({key!r}): wall_time {wall_time!r}; allowed: "
                                 "seconds >= 0, or None")
            wall_time = float(wall_time)
        if not isinstance(payload, dict):
            raise ValueError(f"Store.put({key!r}): payload must be a dict, got "
                             f"{type(payload).__name__}")
        try:
            text = json.dumps(payload, allow_nan=False, separators=(",", ":"))
        except (ValueError, TypeError) as err:
            raise ValueError(f"Store.put({key!r}): payload is not strict JSON ({err}); "
                             "turn NaN and infinities into None and arrays into lists "
                             "first") from None
        cur = self._db.execute(
            "INSERT OR IGNORE INTO evaluations (key, version, kind, status, payload, "
            "reason, wall_time, created) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (key, self.version, kind, status, text, reason, wall_time, _now()))
        return cur.rowcount == 1

    def get(self, key):
        """The record of ``key`` written by this store's version, or None.

        Parameters
        ----------
        key : str

        Returns
        -------
        Record or None
            None when the key is not stored, or was stored by another polelocus version
            (never reused; see :meth:`foreign_records`).
        """
        row = self._db.execute(f"SELECT {_COLUMNS} FROM evaluations WHERE key = ? "
                               "AND version = ?", (key, self.version)).fetchone()
        return None if row is None else _record(row)

    def get_many(self, keys):
        """The stored records of ``keys`` (this version only), as ``{key: Record}``.

        Parameters
        ----------
        keys : iterable of str

        Returns
        -------
        dict
            Only the keys that are stored by this version appear.
        """
        keys = list(dict.fromkeys(keys))
        out = {}
        step = 500                             # below SQLite's bound-parameter limit
        for i in range(0, len(keys), step):
            part = keys[i:i + step]
            marks = ", ".join("?" * len(part))
            rows = self._db.execute(f"SELECT {_COLUMNS} FROM evaluations WHERE version = ? "
                                    f"AND key IN ({marks})", (self.version, *part))
            out.update((r.key, r) for r in map(_record, rows))
        return out

    def records(self, kind=None, status=None):
        """Every record of this version, optionally of one kind and status, oldest first.

        Parameters
        ----------
        kind : str, optional
        status : {"done", "failed"}, optional

        Returns
        -------
        list of Record
        """
        sql, args = f"SELECT {_COLUMNS} FROM evaluations WHERE version = ?", [self.version]
        if kind is not None:
            sql, args = sql + " AND kind = ?", args + [kind]
        if status is not None:
            if status not in STATUSES:
                raise ValueError(f"Store.records: status {status!r}; allowed: "
                                 + ", ".join(STATUSES))
            sql, args = sql + " AND status = ?", args + [status]
        return [_record(r) for r in self._db.execute(sql + " ORDER BY rowid", args)]

    def counts(self):
        """Records of this version per kind and status.

        Returns
        -------
        dict
            ``{kind: {"done": int, "failed": int}}``.
        """
        out = {}
        rows = self._db.execute("SELECT kind, status, COUNT(*) FROM evaluations WHERE "
                                "version = ? GROUP BY kind, status", (self.version,))
        for kind, status, n in rows:
            out.setdefault(kind, dict.fromkeys(STATUSES, 0))[status] = n
        return out

    def foreign_records(self):
        """Records written by another polelocus version (never returned by :meth:`get`).

        Returns
        -------
        int
        """
        (n,) = self._db.execute("SELECT COUNT(*) FROM evaluations WHERE version != ?",
                                (self.version,)).fetchone()
        return n

    def integrity_check(self):
        """SQLite's ``PRAGMA integrity_check``: ``"ok"`` for a sound file.

        Returns
        -------
        str
            ``"ok"``, or SQLite's description of the damage.
        """
        rows = self._db.execute("PRAGMA integrity_check").fetchall()
        return "\n".join(r[0] for r in rows)
