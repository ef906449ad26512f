"""The example model and event model of the model-file specification, as Python dicts."""

SPEC_MODEL = {
    "agents": ["a", "b"],
    "worlds": {"w0": ["p", "track(A1,p11_1)"], "w1": ["p"], "w2": []},
    "relations": {
        "a": {"partition": [["w0", "w1"], ["w2"]]},
        "b": {"edges": [["w0", "w0"], ["w0", "w2"], ["w1", "w1"], ["w2", "w2"]]},
    },
    "beliefs": {"a": {"edges": [["w0", "w1"], ["w1", "w1"], ["w2", "w2"]]}},
    "designated": ["w0"],
}
SPEC_EVENT_MODEL = {
    "agents": ["a", "b"],
    "events": {"e0": {"pre": "p", "post": {"q": "false"}}, "e1": {"pre": "true"}},
    "relations": {"a": {"partition": [["e0", "e1"]]}, "b": {"partition": [["e0"], ["e1"]]}},
    "designated": ["e0"],
}
