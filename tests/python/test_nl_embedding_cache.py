"""The embedding grounder's caches and model calls, with a stand-in encoder that counts
what it is asked (no model needed): region matrices once per map, phrases once, both
caches bounded, a batch per call, and no model at all when lexical grounding suffices."""

from __future__ import annotations

import numpy as np
import pytest
from nl_town import town
from test_nl_grounding_many import TrigramModel

from ltlplan.nl import UnknownReferenceError, translate
from ltlplan.nl import embeddings as emb_mod
from ltlplan.nl.embeddings import EmbeddingGrounder, phrase_text, region_text
from ltlplan.nl.grounding import coerce_regions

TOWN = coerce_regions(town())


def test_region_matrix_is_encoded_once_per_map_in_one_batch() -> None:
    model = TrigramModel()
    g = EmbeddingGrounder(model)
    g.rank("the noodle shop", TOWN)
    g.rank("the pizza place", TOWN)
    g.rank("the noodle shop", TOWN)
    region_batches = [c for c in model.calls if len(c) == len(TOWN)]
    assert len(region_batches) == 1 and region_batches[0] == [region_text(r) for r in TOWN]
    phrases = [t for c in model.calls if len(c) != len(TOWN) for t in c]
    assert phrases == [phrase_text("the noodle shop"), phrase_text("the pizza place")]
    assert g.cache_info()["encode_calls"] == 3


def test_ranking_matches_a_fresh_computation() -> None:
    # the cached path against a slow oracle: encode everything again, no cache
    model = TrigramModel()
    g = EmbeddingGrounder(model, map_cache=4, phrase_cache=8)
    for phrase in ["the thai place", "sushi", "the bread shop", "the thai place", "a vet"]:
        got = g.rank(phrase, TOWN)
        texts = [region_text(r) for r in TOWN]
        mat = np.asarray(TrigramModel().encode(texts), dtype=float)
        mat /= np.linalg.norm(mat, axis=1, keepdims=True)
        q = np.asarray(TrigramModel().encode([phrase_text(phrase)]), dtype=float)[0]
        q /= np.linalg.norm(q)
        sims = mat @ q
        want = sorted(
            ((r.name, float(s)) for r, s in zip(TOWN, sims, strict=True)), key=lambda x: (-x[1], x[0])
        )
        assert [r for r, _ in got] == [r for r, _ in want]
        assert np.allclose([s for _, s in got], [s for _, s in want])


def test_caches_are_bounded_least_recently_used_out() -> None:
    model = TrigramModel()
    g = EmbeddingGrounder(model, map_cache=2, phrase_cache=3)
    maps = [coerce_regions([f"a{i}", f"b{i}", "kitchen"]) for i in range(3)]
    for m in maps:
        g.rank("the kitchen", m)
    assert g.cache_info()["maps"] == 2
    n = len(model.calls)
    g.rank("the kitchen", maps[2])  # still cached
    assert len(model.calls) == n
    g.rank("the kitchen", maps[0])  # dropped: encoded again
    assert len(model.calls) == n + 1
    for p in ["red place", "blue place", "green place", "pink place"]:
        g.rank(p, maps[0])
    info = g.cache_info()
    assert info["phrases"] == 3 and info["phrase_cache"] == 3
    with pytest.raises(ValueError, match="cache size"):
        EmbeddingGrounder(model, map_cache=-1)


def test_prefetch_encodes_phrases_in_one_batch() -> None:
    model = TrigramModel()
    g = EmbeddingGrounder(model)
    g.prefetch(["the vet", "the grocer", "the vet"], TOWN)
    assert [len(c) for c in model.calls] == [len(TOWN), 2]
    g.rank("the vet", TOWN)
    g.rank("the grocer", TOWN)
    assert len(model.calls) == 2


def test_a_command_encodes_each_unknown_phrase_once() -> None:
    model = TrigramModel()
    g = EmbeddingGrounder(model, threshold=0.99, margin=0.5)  # nothing is close enough
    with pytest.raises(ValueError):
        translate("go to the zeppelin hangar", list(TOWN), embeddings=g)
    phrases = [t for c in model.calls if len(c) != len(TOWN) for t in c]
    assert len(phrases) == len(set(phrases)) >= 1


def test_no_model_call_when_lexical_grounding_suffices(monkeypatch) -> None:
    def no_model(*a, **k):
        raise AssertionError("the embedding model was asked for although no phrase needed it")

    monkeypatch.setattr(emb_mod, "default_grounder", no_model)
    for text in ["Go to the bakery.", "Go to Andaz, then the Chinese restaurant.", "avoid Fenwick Park"]:
        assert translate(text, list(TOWN), embeddings=True).ltl


def test_bad_model_objects_and_outputs() -> None:
    with pytest.raises(TypeError, match="encode"):
        EmbeddingGrounder(object())

    class Wrong:
        def encode(self, texts):
            return np.zeros((len(texts) + 1, 4))

    with pytest.raises(ValueError, match="shape"):
        EmbeddingGrounder(Wrong()).rank("the kitchen", coerce_regions(["kitchen", "hall"]))
    with pytest.raises(ValueError, match="threshold"):
        EmbeddingGrounder(TrigramModel(), threshold=2.0)


def test_an_empty_ranking_is_an_unknown_place() -> None:
    g = EmbeddingGrounder(TrigramModel(), threshold=0.0, margin=0.0)
    with pytest.raises(UnknownReferenceError) as ei:
        translate("Visit g7.", ["g1", "g2", "g3"], embeddings=g)
    assert ei.value.phrase == "g7"


class KeywordModel:
    """Vectors that count a few keywords: "noodle shop" is exactly the noodle bar."""

    WORDS = ("noodle", "bread", "pizza", "book")

    def encode(self, texts):
        return np.array([[t.lower().count(w) + 1e-3 * k for k, w in enumerate(self.WORDS)] for t in texts])


def test_the_translation_says_whether_embeddings_took_part(monkeypatch) -> None:
    grounder = EmbeddingGrounder(KeywordModel())
    places = list(TOWN)
    assert translate("Go to the bakery.", places, embeddings=grounder).embeddings == "not needed"
    assert translate("Go to the bakery.", places, embeddings=False).embeddings == "off"
    tr = translate("Go to the noodle shop.", places, embeddings=grounder)
    assert tr.ltl == "F noodle_bar_umi" and tr.groundings["noodle shop"].method == "embedding"
    assert tr.embeddings == "used" and tr.to_dict()["embeddings"] == "used"
    monkeypatch.setattr(emb_mod, "default_grounder", lambda required=False: None)
    assert translate("Go to the bakery.", places, embeddings="auto").embeddings == "not needed"
    with pytest.raises(UnknownReferenceError):  # the model is missing: reported, not guessed
        translate("Go to the noodle shop.", places, embeddings="auto")
