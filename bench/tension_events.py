"""
Slack episodes and snap loads read from tension series (N, one sample per tick).

* a slack episode of a series: from a sample at or below ``threshold`` (N) to the last
  such sample before the series next exceeds ``release`` (N), so that the flicker of a
  slack line (single samples of a few threshold's worth) does not split an episode.
  The benchmarks put the threshold at :data:`SLACK_FRACTION` and the release at
  :data:`RELEASE_FRACTION` of the line's static tension: our tension is exactly 0 on a
  slack segment, MoorDyn's fairlead tension is not (its damping acts on slack segments
  too, a few N on §11), and both stay below 1 % of the static tension there;
* a snap: the end of a slack episode, the tension rising from (about) 0; its load is the
  largest sample of the taut spell that follows (up to the next slack episode, at most
  :data:`SNAP_WINDOW` after the rise), with its time.  On §11 the rise after the first
  slack episodes takes about 2 s, with the axial ringing (periods of about 15 ms)
  aliased into small wiggles by the sampling, so the first local maximum would be a
  wiggle, not the load.  Peaks are the tick samples (0.01 s apart), not the continuous
  maximum: the same sampling for every run compared;
* :func:`match_snaps` pairs the snaps of a run with those of a reference (same line, rise
  within ``tolerance``), for the peak and time errors of :func:`snap_errors`.

Used by ``bench/compare_moordyn.py`` and ``bench/convergence.py``; not a script.
"""
import math

import numpy as np

SLACK_FRACTION = 0.01   # slack threshold, fraction of the line's static tension
RELEASE_FRACTION = 0.1  # an episode ends when the tension next exceeds this fraction
SNAP_WINDOW = 5.0       # s after the rise at most (one wave period of the cases)
MATCH_TOLERANCE = 0.5   # s between the rises of two snaps taken as the same snap


def slack_episodes(series: np.ndarray, threshold: float, release: float = None) -> list:
    """
    Return the slack episodes of ``series``: (first, last, ended) sample indices.

    ``last`` is the last sample at or below ``threshold`` before the series exceeds
    ``release`` (default ``threshold``); ``ended`` is False for an episode still on at the
    end of the series.
    """
    release = threshold if release is None else release
    episodes, first, last = [], None, None
    for k, value in enumerate(np.asarray(series)):
        if value <= threshold:
            first = k if first is None else first
            last = k
        elif first is not None and value > release:
            episodes.append((first, last, True))
            first = None
    if first is not None:
        episodes.append((first, last, False))
    return episodes


def snaps(times: np.ndarray, series: np.ndarray, threshold: float, release: float,
          window: float = SNAP_WINDOW) -> list:
    """
    Return the snaps of one tension series: dicts of ``rise`` (s), ``peak`` (N), ``at`` (s).

    ``threshold`` and ``release`` as in :func:`slack_episodes`; an episode still on at the
    end of the series has no snap.
    """
    times, series = np.asarray(times), np.asarray(series)
    episodes = slack_episodes(series, threshold, release)
    out = []
    for k, (_, last, ended) in enumerate(episodes):
        if not ended:
            continue
        rise = last + 1
        end = episodes[k + 1][0] if k + 1 < len(episodes) else len(series)
        end = min(end, int(np.searchsorted(times, times[rise] + window, side='right')))
        at = rise + int(np.argmax(series[rise:end]))
        out.append({'rise': float(times[rise]), 'peak': float(series[at]),
                    'at': float(times[at])})
    return out


def line_snaps(times: np.ndarray, tensions: np.ndarray, static: np.ndarray,
               names: list) -> list:
    """
    Return the snaps of every column of ``tensions`` (N, rows at ``times``), by time.

    ``static`` (N, per column) sets each line's threshold; each snap gets its ``line``.
    """
    out = []
    for column, name in enumerate(names):
        threshold = SLACK_FRACTION * float(static[column])
        release = RELEASE_FRACTION * float(static[column])
        out += [dict(snap, line=name)
                for snap in snaps(times, tensions[:, column], threshold, release)]
    return sorted(out, key=lambda snap: snap['rise'])


def match_snaps(reference: list, run: list, tolerance: float = MATCH_TOLERANCE) -> list:
    """
    Return, per snap of ``reference``, the snap of ``run`` on its line nearest in rise time.

    None where ``run`` has no snap of that line within ``tolerance`` (s); each snap of
    ``run`` is used once.
    """
    used, out = set(), []
    for ref in reference:
        best, gap = None, tolerance
        for k, snap in enumerate(run):
            if k in used or snap['line'] != ref['line']:
                continue
            if abs(snap['rise'] - ref['rise']) <= gap:
                best, gap = k, abs(snap['rise'] - ref['rise'])
        if best is not None:
            used.add(best)
        out.append(None if best is None else run[best])
    return out


def snap_errors(reference: list, run: list) -> dict:
    """
    Return the snap figures of ``run`` against ``reference`` (lists of :func:`line_snaps`).

    ``snaps`` (of the run), ``matched``, ``missed`` (reference snaps without a match),
    ``extra`` (run snaps matched to none), ``peak_mean`` / ``peak_max`` (N, mean and
    largest |peak - reference peak| over the matched) and ``shift_mean`` / ``shift_max``
    (s, the same for the time of the peak); NaN without matches.
    """
    pairs = [(ref, snap) for ref, snap in zip(reference, match_snaps(reference, run))
             if snap is not None]
    peak = np.array([abs(snap['peak'] - ref['peak']) for ref, snap in pairs])
    shift = np.array([abs(snap['at'] - ref['at']) for ref, snap in pairs])

    def stat(values, reduce):
        return float(reduce(values)) if len(values) else math.nan

    return {'snaps': len(run), 'matched': len(pairs), 'missed': len(reference) - len(pairs),
            'extra': len(run) - len(pairs), 'peak_mean': stat(peak, np.mean),
            'peak_max': stat(peak, np.max), 'shift_mean': stat(shift, np.mean),
            'shift_max': stat(shift, np.max)}
