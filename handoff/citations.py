"""How to cite a run: the papers whose methods it used, as BibTeX (issue 25, item 5).

Each stage lists the methods it used, the way REBOUND's ``Simulation.cite()`` does: only
the physics a run enabled, each paper with what it was used for. A citation is a dict

    {"key": BibTeX key, "for": what the run used it for, "reference": one line of text,
     "bibtex": the BibTeX entry}

stored in the stage's JSON output (``summary.json`` of ``sph run``, ``handoff.json``,
``remnant.json``), so ``sph cite RUN_DIR`` prints them without this code's tables.

This module is the leaf of the three packages (sph imports reaccumulation, which imports
handoff; handoff imports neither at import time: only its energy balance of a large state
loads ``sph.gravity.tree``, inside the call, for its tree potentials), so it holds the entry format and the references that
more than one stage uses; each stage keeps the entries only it uses (one home per
reference): :mod:`sph.citations` and :mod:`reaccumulation.citations`. The bibliographic
data are those of ``docs/references.md``; a DOI is given only where it was checked (Jutzi
2015 against the paper's own page in docs/references.md, Rein & Liu 2012 against REBOUND's
``cite()`` output).
"""
from __future__ import annotations

import json
from pathlib import Path


def entry(key, kind, authors, year, title, venue, volume=None, pages=None, doi=None,
          publisher=None, number=None):
    """A bibliography entry (``kind``: article, book, techreport, incollection)."""
    return {"key": key, "kind": kind, "authors": list(authors), "year": year, "title": title,
            "venue": venue, "volume": volume, "pages": pages, "doi": doi,
            "publisher": publisher, "number": number}


#: the references shared by more than one stage
JUTZI_2015 = entry("Jutzi2015", "article", ["Jutzi, M."], 2015,
                   "SPH calculations of asteroid disruptions: The role of pressure dependent "
                   "failure models", "Planetary and Space Science", 107, "3--9",
                   doi="10.1016/j.pss.2014.09.012")
BENZ_ASPHAUG_1999 = entry("Benz1999", "article", ["Benz, W.", "Asphaug, E."], 1999,
                          "Catastrophic disruptions revisited", "Icarus", 142, "5--20")
REIN_LIU_2012 = entry("Rein2012", "article", ["Rein, H.", "Liu, S.-F."], 2012,
                      "REBOUND: an open-source multi-purpose N-body code for collisional "
                      "dynamics", "Astronomy and Astrophysics", 537, "A128",
                      doi="10.1051/0004-6361/201118085")
BARNES_HUT_1986 = entry("Barnes1986", "article", ["Barnes, J.", "Hut, P."], 1986,
                        "A hierarchical O(N log N) force-calculation algorithm", "Nature", 324,
                        "446--449")


def bibtex(e: dict) -> str:
    """The BibTeX text of an entry."""
    fields = [("author", " and ".join(e["authors"])), ("title", "{" + e["title"] + "}"),
              ("year", str(e["year"]))]
    venue_field = {"article": "journal", "incollection": "booktitle", "techreport":
                   "institution", "book": "publisher"}[e["kind"]]
    if e["kind"] != "book":
        fields.append((venue_field, e["venue"]))
    if e.get("publisher"):
        fields.append(("publisher", e["publisher"]))
    elif e["kind"] == "book":
        fields.append(("publisher", e["venue"]))
    for name in ("volume", "number", "pages", "doi"):
        if e.get(name) is not None:
            fields.append((name, str(e[name])))
    body = ",\n".join(f"  {name} = {{{value}}}" for name, value in fields)
    return f"@{e['kind']}{{{e['key']},\n{body}\n}}"


def reference_text(e: dict) -> str:
    """One line: authors (year). Title. Venue volume, pages. doi."""
    text = f"{', '.join(e['authors'])} ({e['year']}). {e['title']}. {e['venue']}"
    if e.get("volume") is not None:
        text += f" {e['volume']}"
    if e.get("pages"):
        text += f", {e['pages'].replace('--', '-')}"
    text += "."
    if e.get("doi"):
        text += f" doi:{e['doi']}"
    return text


def citation(e: dict, used_for: str) -> dict:
    """The record a stage stores: key, what it was used for, the text and the BibTeX."""
    return {"key": e["key"], "for": used_for, "reference": reference_text(e),
            "bibtex": bibtex(e)}


def merge(*lists) -> list:
    """Citation lists joined in order, each key once, its uses (``for``, joined by "; ")
    each once: a later stage's list repeats the earlier ones' records."""
    out, seen = [], {}
    for records in lists:
        for record in records or []:
            if record["key"] in seen:
                first = seen[record["key"]]
                uses = first["for"].split("; ")
                uses += [u for u in record["for"].split("; ") if u not in uses]
                first["for"] = "; ".join(uses)
                continue
            copy = dict(record)
            seen[record["key"]] = copy
            out.append(copy)
    return out


def upstream_sph_citations(snapshot_path) -> list:
    """The SPH run's citations: ``summary.json`` beside the snapshot, if it is there (a
    snapshot written by another code has none; the handoff then cites only itself)."""
    summary = Path(snapshot_path).resolve().parent / "summary.json"
    try:
        with open(summary, encoding="utf-8") as f:
            return list(json.load(f).get("citations") or [])
    except (OSError, ValueError, AttributeError):
        return []


def handoff_citations(snapshot_path, tree_potential=False) -> list:
    """What ``handoff.json`` cites: the SPH run's list, then the handoff's own methods
    (``tree_potential``: the energy balance's potentials came from the tree)."""
    own = [citation(JUTZI_2015, "the SPH-to-N-body pipeline and its energy-balance measure "
                                "(Jutzi 2015 sec. 3, handoff)"),
           citation(BENZ_ASPHAUG_1999, "largest remnant by the energy balance (handoff)"),
           citation(REIN_LIU_2012, "the REBOUND simulation file of the bodies (handoff)")]
    if tree_potential:
        own.append(citation(BARNES_HUT_1986, "tree potentials of the energy balance (handoff)"))
    return merge(upstream_sph_citations(snapshot_path), own)
