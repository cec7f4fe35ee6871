"""How two cases differ, field by field: what a study checks before it reuses a run's
folder, and what the report turns into the --set options that make a run again."""

IGNORED = {("run", "threads")}  # a run setting, not part of what the run computes


def _comparable(case):
    d = case.to_dict()
    for sec, key in IGNORED:
        d.get(sec, {}).pop(key, None)
    return d


def differences(a, b):
    """The fields in which cases a and b differ (run.threads aside): [(key, in a, in b)]."""
    a, b = _comparable(a), _comparable(b)
    out = []
    for sec in sorted(set(a) | set(b)):
        for key in sorted(set(a.get(sec, {})) | set(b.get(sec, {}))):
            va, vb = a.get(sec, {}).get(key), b.get(sec, {}).get(key)
            if va != vb:
                out.append((f"{sec}.{key}", va, vb))
    return out
