"""
The reporting shared by the benchmark scripts: run header, load samples, Markdown output.

* :func:`header`: the Markdown lines that say when, on what and how a run was made: UTC
  date, git commit of the working tree (``git rev-parse``, and whether files differ from
  it: ``git status --porcelain``; both read-only), the command line, core count, load
  average at the start and the versions of Python, numpy, scipy and MoorDyn;
* :class:`LoadMonitor`: samples of the 1-minute load average (``os.getloadavg``) taken
  around each timed run of a case; the benchmark itself keeps about one core busy, so
  about 1 on an otherwise idle machine;
* :func:`table`: a Markdown table from a header and rows;
* :func:`write_markdown`: writes a report to a file, between the lines
  :data:`BEGIN` and :data:`END` if the file has them (the rest of the file is kept:
  prose written around the results), else as the whole file.

Used by ``bench/compare_moordyn.py`` and ``bench/convergence.py``; not a script.
"""
import datetime
import os
from pathlib import Path
import platform
import shlex
import subprocess
import sys

ROOT = Path(__file__).resolve().parents[1]
BEGIN = '<!-- results of {script}: begin -->'
END = '<!-- results of {script}: end -->'


def git(*args: str) -> str:
    """Return the output of a read-only git command in the repository ('' if it fails)."""
    try:
        return subprocess.run(['git', *args], cwd=ROOT, capture_output=True, text=True,
                              timeout=30, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ''


def commit() -> str:
    """Return the commit of the working tree, with the number of files that differ."""
    head = git('rev-parse', '--short=12', 'HEAD') or 'unknown'
    changed = [line for line in git('status', '--porcelain').splitlines() if line.strip()]
    return f'{head} (+ {len(changed)} changed files in the working tree)' if changed else head


def versions() -> str:
    """Return the versions of the interpreter and of the numerical packages."""
    from importlib import metadata
    out = [f'Python {platform.python_version()}']
    for name in ('numpy', 'scipy', 'numba', 'moordyn'):
        try:
            out.append(f'{name} {metadata.version(name)}')
        except metadata.PackageNotFoundError:
            pass
    return ', '.join(out)


def interpreter() -> str:
    """Return the Python interpreter's path, relative to the repository if inside it."""
    path = Path(sys.executable)
    try:
        return str(path.relative_to(ROOT))
    except ValueError:
        return str(path)


def header(title: str, argv: list = None) -> str:
    """Return the Markdown title and the run's header lines."""
    argv = sys.argv if argv is None else argv
    load = ', '.join(f'{value:.2f}' for value in os.getloadavg())
    date = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
    return '\n'.join([
        f'## {title}', '',
        f'- date: {date}',
        f'- git commit: {commit()}',
        f'- command: `{shlex.join([interpreter(), *argv])}`',
        f'- machine: {os.cpu_count()} cores ({platform.machine()}, {platform.system()}), '
        f'load average (1, 5, 15 min) at the start {load}; the run itself keeps about one '
        f'core busy',
        f'- software: {versions()}', ''])


class LoadMonitor:
    """Samples of the 1-minute load average, taken with :meth:`sample`."""

    def __init__(self) -> None:
        self.samples = []

    def sample(self) -> None:
        """Record the present 1-minute load average."""
        self.samples.append(os.getloadavg()[0])

    def summary(self) -> str:
        """Return 'min-max (n samples)' of the samples, or 'n/a'."""
        if not self.samples:
            return 'n/a'
        return f'{min(self.samples):.2f}-{max(self.samples):.2f}'


def table(head: list, rows: list) -> str:
    """Return a Markdown table of ``head`` (column titles) and ``rows`` (lists of cells)."""
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    lines += ['| ' + ' | '.join(str(cell) for cell in row) + ' |' for row in rows]
    return '\n'.join(lines)


def write_markdown(path: Path, text: str, script: str) -> None:
    """
    Write ``text`` to ``path``: between the result markers of ``script`` if present.

    The markers are :data:`BEGIN` and :data:`END` formatted with ``script`` (the file name
    of the benchmark), on lines of their own.
    """
    begin, end = BEGIN.format(script=script), END.format(script=script)
    block = f'{begin}\n{text.rstrip()}\n{end}\n'
    path = Path(path)
    old = path.read_text() if path.exists() else ''
    if begin in old and end in old.split(begin, 1)[1]:
        before, rest = old.split(begin, 1)
        after = rest.split(end, 1)[1].lstrip('\n')
        new = before + block + (('\n' + after) if after else '')
    else:
        new = block
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(new)
