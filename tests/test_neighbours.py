"""The cell-list neighbour search equals brute force in 1, 2 and 3D, with variable h."""
import numpy as np
import pytest

from sph.kernels import SUPPORT
from sph.neighbours import NeighbourList, NeighbourOverflow, brute_force_neighbour_count


def _random_state(dim, n, seed):
    rng = np.random.default_rng(seed)
    pos = np.zeros((n, 3))
    pos[:, :dim] = rng.random((n, dim))
    # clustered part: a denser blob, and smoothing lengths varying by a factor ~5
    pos[: n // 4, :dim] = 0.3 + 0.05 * rng.random((n // 4, dim))
    h = (0.02 + 0.08 * rng.random(n)) * (1.0 if dim == 3 else 0.5 if dim == 2 else 0.1)
    return pos, h


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_equals_brute_force(dim):
    pos, h = _random_state(dim, 1500, seed=dim)
    nl = NeighbourList(pos.shape[0])
    nl.build(pos, h, dim)
    counts = brute_force_neighbour_count(pos, h)
    assert np.array_equal(nl.neighbour_count, counts)
    # the sets are identical, not only the counts
    for i in range(0, pos.shape[0], 37):
        found = set(nl.row(i).tolist())
        d = np.linalg.norm(pos - pos[i], axis=1)
        reach = 0.5 * SUPPORT * (h + h[i])
        expected = set(np.nonzero((d < reach) & (np.arange(len(h)) != i))[0].tolist())
        assert found == expected


def test_each_cell_lookup_gives_the_brute_force_lists():
    """The three ways a row of cells is found (a dense key table on a compact level, a row
    table on a level sparse in 3D but not in 2D, a binary search among all cells on a very
    sparse one) each give exactly the brute-force lists, as do the doubled cells of sparse
    levels; the states are built so that each way is taken, which the test checks on the
    tables build_cells returns."""
    from sph.neighbours import build_cells
    rng = np.random.default_rng(21)
    n = 3000
    dense = rng.random((n, 3))                            # a filled cube
    cloud = 40.0 * rng.random((n, 3))                     # ~3 cells apart: sparse in 3D
    cloud[: n // 3] *= 1e4                                # and very sparse in 3D and 2D
    for pos, h, kind in ((dense, rng.uniform(0.08, 0.12, n), "dense"),
                         (40.0 * rng.random((n, 3)), rng.uniform(0.5, 0.7, n), "rows"),
                         (cloud, rng.uniform(0.5, 0.7, n), "search")):
        cells = build_cells(pos, h, 3)
        dense_offset, row_offset = cells[9], cells[11]
        # cells of half the support, twice that where the level fills few of its cells
        cell_side = cells[4] / (0.5 * SUPPORT * h.mean())
        assert cell_side == pytest.approx(1.0 if kind == "dense" else 2.0, rel=1e-5)
        if kind == "dense":
            assert (dense_offset >= 0).all()
        elif kind == "rows":
            assert (dense_offset < 0).all() and (row_offset >= 0).all()
        else:
            assert (dense_offset < 0).all() and (row_offset < 0).all()
        nl = NeighbourList(n)
        nl.build(pos, h, 3)
        assert np.array_equal(nl.neighbour_count, brute_force_neighbour_count(pos, h))
        assert nl.neighbour_count.sum() > n // 10        # there are pairs to find
        for i in range(0, n, 29):
            found = set(nl.row(i).tolist())
            d = np.linalg.norm(pos - pos[i], axis=1)
            expected = set(np.nonzero((d < 0.5 * SUPPORT * (h + h[i]))
                                      & (np.arange(n) != i))[0].tolist())
            assert found == expected


def test_cell_order_is_a_stable_sort_by_level_and_cell():
    """build_cells' permutation equals NumPy's stable argsort of the (level, cell) keys, on a
    compact body (counting sort) and on debris spread so far that its grid is sparse
    (radix sort); the radix sort itself equals a stable argsort on wide, narrow and
    all-equal keys."""
    from sph.neighbours import _radix_argsort, build_cells
    rng = np.random.default_rng(11)
    for v, bound in ((rng.integers(0, 10**12, 5001), 10**12), (rng.integers(0, 5, 999), 5),
                     (np.zeros(7, dtype=np.int64), 1)):
        assert np.array_equal(_radix_argsort(v.astype(np.int64), bound),
                              np.argsort(v, kind="stable"))
    compact, h = _random_state(3, 2000, seed=5)
    spread = compact.copy()
    spread[::3] *= 1e4                   # a third of it flung 1e4 radii out: sparse grid
    for pos in (compact, spread):
        (order, cell_key, cell_start, level_cell_offset, level_size, _, level_extent, lo,
         level_key_base, level_dense_offset, _, _, _) = build_cells(pos, h, 3)
        level = np.zeros(len(h), dtype=np.int64)
        for lv in range(len(level_size)):   # the level of each particle, from its cell
            for c in range(level_cell_offset[lv], level_cell_offset[lv + 1]):
                level[order[cell_start[c]:cell_start[c + 1]]] = lv
        e = level_extent[level]
        coords = ((pos - lo) / level_size[level][:, None]).astype(np.int64)
        keys = level_key_base[level] + (coords[:, 2] * e[:, 1] + coords[:, 1]) * e[:, 0] + coords[:, 0]
        assert np.array_equal(order, np.argsort(keys, kind="stable"))
        assert (level_dense_offset >= 0).any() == (pos is compact)


def test_symmetric():
    pos, h = _random_state(3, 800, seed=7)
    nl = NeighbourList(pos.shape[0])
    nl.build(pos, h, 3)
    pairs = set()
    for i in range(pos.shape[0]):
        for j in nl.row(i):
            pairs.add((i, int(j)))
    assert all((j, i) in pairs for i, j in pairs)


def test_far_debris_does_not_blow_memory():
    # two clumps 1e6 smoothing lengths apart: only occupied cells are stored
    pos, h = _random_state(3, 400, seed=3)
    pos[200:, 0] += 1e5
    nl = NeighbourList(pos.shape[0])
    nl.build(pos, h, 3)
    assert np.array_equal(nl.neighbour_count, brute_force_neighbour_count(pos, h))


def test_overflow_is_reported():
    pos = np.zeros((50, 3))
    pos[:, 0] = np.linspace(0, 1e-3, 50)
    h = np.full(50, 1.0)
    nl = NeighbourList(50, max_neighbours=10)
    with pytest.raises(NeighbourOverflow, match="neighbour overflow: particle"):
        nl.build(pos, h, 3)


def test_full_rows_keep_every_neighbour_and_counting_rows_count_them():
    # every interior particle of a cubic lattice has the same count. Rows of exactly each
    # particle's count are full, and the candidates tested after the last neighbour must
    # not overwrite one (they go to the spare slot); rows with no entry at all (the
    # counting pass of a build) still count every neighbour.
    from sph.neighbours import (EVERY_LIST, _fill_neighbours, build_cells, counting_rows,
                                row_layout)
    g = np.arange(9) * 1.0
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    h = np.full(pos.shape[0], 1.2)
    n = pos.shape[0]
    counts = brute_force_neighbour_count(pos, h)
    cells = build_cells(pos, h, 3)
    counted = np.zeros(n, dtype=np.int64)
    _fill_neighbours(pos, h, 3, *cells, 0.5 * SUPPORT, *counting_rows(n), counted, EVERY_LIST)
    assert np.array_equal(counted, counts)
    start = row_layout(counts)
    lists = np.full(int(start[-1]), -1, dtype=np.int32)
    filled = np.zeros(n, dtype=np.int64)
    _fill_neighbours(pos, h, 3, *cells, 0.5 * SUPPORT, lists, start, filled, EVERY_LIST)
    assert np.array_equal(filled, counts)
    for i in range(n):
        found = sorted(lists[start[i]:start[i] + counts[i]].tolist())
        d = np.linalg.norm(pos - pos[i], axis=1)
        expected = np.nonzero((d < 0.5 * SUPPORT * (h + h[i])) & (np.arange(n) != i))[0]
        assert found == expected.tolist()


def test_a_build_sizes_every_row_to_its_list_and_finds_the_same_lists_again():
    # the build lays the rows out for its counts inside the array it has, so the rows it
    # leaves are sized ROW_HEADROOM x count + ROW_SLACK whatever was there before (they
    # shrink for shorter lists), and a build with the same input as an earlier one finds
    # the same lists in the same order
    from sph.neighbours import ROW_HEADROOM, ROW_SLACK, row_capacity
    pos, h = _random_state(3, 1200, seed=7)
    nl = NeighbourList(pos.shape[0])
    nl.build(pos, h, 3)
    first = [nl.row(i).copy() for i in range(pos.shape[0])]
    assert np.array_equal(row_capacity(nl.neighbour_start),
                          (ROW_HEADROOM * nl.neighbour_count).astype(np.int64) + ROW_SLACK)
    nl.build(pos, 0.5 * h, 3)         # smaller lists: the rows shrink
    assert row_capacity(nl.neighbour_start).sum() < sum(len(r) for r in first) * ROW_HEADROOM
    nl.build(pos, h, 3)
    assert all(np.array_equal(nl.row(i), first[i]) for i in range(pos.shape[0]))


def test_skin_list_is_reused_and_stays_a_superset():
    # a Verlet list with skin s holds every pair inside the support as long as each particle
    # moved less than s * SUPPORT/2 * h (minus its growth of h); after a larger move it is
    # rebuilt. Checked against brute force at the displaced positions.
    pos, h = _random_state(3, 1200, seed=11)
    skin = 0.2
    nl = NeighbourList(pos.shape[0], skin=skin)
    assert nl.update(pos, h, 3) is True
    rng = np.random.default_rng(5)
    for step in range(5):
        # random moves up to 45 % of the allowance, in a random direction
        u = rng.standard_normal((pos.shape[0], 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        pos = pos + (0.09 * skin * 0.5 * SUPPORT * h * rng.random(pos.shape[0]))[:, None] * u
        rebuilt = nl.update(pos, h, 3)
        assert rebuilt is False, f"step {step}: rebuilt although inside the skin"
        for i in range(0, pos.shape[0], 7):
            listed = set(nl.row(i).tolist())
            d = np.linalg.norm(pos - pos[i], axis=1)
            inside = np.nonzero((d < 0.5 * SUPPORT * (h + h[i])) & (np.arange(len(h)) != i))[0]
            assert set(inside.tolist()) <= listed
    # growing h beyond the skin, or a large move, forces a rebuild
    assert nl.update(pos, h * (1 + 1.01 * skin), 3) is True
    assert nl.update(pos, h * (1 + 1.01 * skin), 3) is False
    pos[0, 0] += 2.0 * h[0]
    assert nl.update(pos, h * (1 + 1.01 * skin), 3) is True


def test_skin_must_be_non_negative():
    with pytest.raises(ValueError, match="skin"):
        NeighbourList(10, skin=-0.1)


def _check_lists(nl, pos, h):
    """Every pair inside the support is listed (both ways), and no row holds a duplicate."""
    n = pos.shape[0]
    for i in range(n):
        row = nl.row(i)
        assert len(set(row.tolist())) == row.size, f"duplicate in the list of {i}"
        d = np.linalg.norm(pos - pos[i], axis=1)
        inside = np.nonzero((d < 0.5 * SUPPORT * (h + h[i])) & (np.arange(n) != i))[0]
        assert set(inside.tolist()) <= set(row.tolist()), f"pair missing from the list of {i}"


def test_skin_repair_of_a_few_particles_keeps_every_pair():
    # a few particles jump beyond their skin (an impactor, a free surface): their lists are
    # repaired in place (no full build) and the lists still hold every pair inside the
    # support, without duplicates; many jumpers (> MAX_REPAIRED_FRACTION of all) trigger a
    # full build
    from sph.neighbours import MAX_REPAIRED_FRACTION
    pos, h = _random_state(3, 1200, seed=3)
    skin = 0.2
    nl = NeighbourList(pos.shape[0], skin=skin)
    nl.update(pos, h, 3)
    rng = np.random.default_rng(8)
    allowance = skin * 0.5 * SUPPORT * h
    for step in range(6):
        u = rng.standard_normal(pos.shape)
        u /= np.linalg.norm(u, axis=1)[:, None]
        pos = pos + (0.05 * allowance)[:, None] * u          # everybody drifts a little
        jumpers = rng.choice(pos.shape[0], size=12, replace=False)
        pos[jumpers] += (3.0 * allowance[jumpers])[:, None] * u[jumpers]
        builds, repairs = nl.builds, nl.repairs
        assert nl.update(pos, h, 3) is True
        assert (nl.builds, nl.repairs) == (builds, repairs + 1), f"step {step}"
        _check_lists(nl, pos, h)
    many = rng.choice(pos.shape[0], size=int(MAX_REPAIRED_FRACTION * pos.shape[0]) + 1,
                      replace=False)
    pos[many, 0] += 2.0 * allowance[many]
    builds = nl.builds
    assert nl.update(pos, h, 3) is True and nl.builds == builds + 1
    _check_lists(nl, pos, h)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_skin_repair_of_a_compact_region_keeps_every_pair(dim):
    # a fifth of the particles -- the slab nearest x = 1, as a shocked region or an impactor
    # -- moves past its skin and grows h: the repair searches their lists and those of their
    # halo afresh (no full build); every pair inside the support is then listed both ways,
    # without duplicates, in 1, 2 and 3 dimensions, over three successive repairs
    pos, h = _random_state(dim, 1500, seed=11 + dim)
    skin = 0.1
    nl = NeighbourList(pos.shape[0], skin=skin)
    nl.update(pos, h, dim)
    region = np.argsort(pos[:, 0])[-300:]
    for step in range(3):
        pos = pos.copy()
        pos[region, 0] += 1.5 * skin * 0.5 * SUPPORT * h[region]
        h = h.copy()
        h[region[::3]] *= 1.0 + 0.5 * skin
        builds, repairs = nl.builds, nl.repairs
        assert nl.update(pos, h, dim) is True
        assert (nl.builds, nl.repairs) == (builds, repairs + 1), f"step {step}"
        _check_lists(nl, pos, h)


def test_repair_appends_to_the_halo_and_leaves_other_lists_alone():
    # a repair searches only the moved particles' lists; every other list that must now
    # hold a moved particle gets it appended once (the pair test is symmetric, so those are
    # the lists the moved particles' new lists name), and every list the repair does not
    # concern keeps its entries in their order, so the repair costs the moved particles'
    # searches only. Checked against the pair test on the records (the invariant) and
    # against brute force at the new positions.
    pos, h = _random_state(3, 1200, seed=21)
    skin = 0.1
    nl = NeighbourList(pos.shape[0], skin=skin)
    nl.update(pos, h, 3)
    before = [nl.row(i).copy() for i in range(pos.shape[0])]
    rng = np.random.default_rng(4)
    jumpers = rng.choice(pos.shape[0], size=15, replace=False)
    pos = pos.copy()
    pos[jumpers, 0] += 2.5 * skin * 0.5 * SUPPORT * h[jumpers]
    repairs = nl.repairs
    assert nl.update(pos, h, 3) is True and nl.repairs == repairs + 1
    _check_lists(nl, pos, h)
    moved = set(jumpers.tolist())
    reach = 0.5 * SUPPORT * (1.0 + skin) * h
    for i in range(pos.shape[0]):
        if i in moved:
            continue
        row = nl.row(i)
        old = before[i]
        # the old entries first, unchanged, then the moved particles that now reach i
        assert np.array_equal(row[: old.size], old), f"list {i} was rewritten"
        added = row[old.size:].tolist()
        assert set(added) <= moved, f"list {i} gained a particle that did not move"
        reaching = {b for b in moved
                    if np.linalg.norm(pos[b] - pos[i]) < reach[b] + reach[i]}
        assert reaching <= set(row.tolist()), f"list {i} lacks a moved particle"


def test_repair_that_would_overflow_a_row_widens_it_instead_of_rebuilding():
    # each row has room for ROW_HEADROOM x its list + ROW_SLACK: when appending the moved
    # particles would overflow one, the repair widens the rows (an O(N) copy) and goes on,
    # without a full build, and the lists still hold every pair
    from sph.neighbours import row_capacity
    pos, h = _random_state(3, 800, seed=6)
    skin = 0.1
    nl = NeighbourList(pos.shape[0], skin=skin)
    nl.update(pos, h, 3)
    target = int(np.argmax(nl.neighbour_count))
    width = int(row_capacity(nl.neighbour_start)[target])
    # move enough particles onto the fullest particle to exceed its row
    free = width - int(nl.neighbour_count[target])
    far = np.argsort(np.linalg.norm(pos - pos[target], axis=1))[-(free + 5):]
    pos = pos.copy()
    pos[far] = pos[target] + 1e-3 * h[target] * np.random.default_rng(1).random((far.size, 3))
    builds, repairs = nl.builds, nl.repairs
    assert nl.update(pos, h, 3) is True
    assert (nl.builds, nl.repairs) == (builds, repairs + 1) and nl.widenings >= 1
    assert row_capacity(nl.neighbour_start)[target] > width
    assert nl.neighbour_count[target] > width
    _check_lists(nl, pos, h)
    # the append itself counts the lists it could not complete and never writes past the
    # width: a full list (3 of 3) offered one new and one held particle
    from sph.neighbours import _insert_incoming
    lists = np.array([5, 6, 7, -1, 0, -1, -1, -1], dtype=np.int32)
    rows = np.array([0, 4, 8])              # two rows of 3 entries and a spare slot
    count = np.array([3, 1])
    start = np.array([0, 2, 3])
    source = np.array([6, 9, 9], dtype=np.int32)
    assert _insert_incoming(start, source, lists, rows, count) == 1
    assert lists[:4].tolist() == [5, 6, 7, -1] and count[0] == 3
    assert lists[4:6].tolist() == [0, 9] and count[1] == 2


def test_rows_are_laid_out_anew_in_place_or_copied_to_the_same_lists():
    # a build's new rows are shorter for some lists and longer for others; the lists are
    # moved inside one array (down-movers first to last, then up-movers last to first).
    # Where another reference to the array forbids the in-place resize, a widening copies
    # them into a new array instead: both give the same lists
    from sph.neighbours import _move_rows, row_capacity, row_layout
    rng = np.random.default_rng(3)
    for trial in range(200):
        n = int(rng.integers(1, 12))
        count = rng.integers(0, 6, n)
        old_start = row_layout(count + rng.integers(0, 4, n))
        new_start = row_layout(count + rng.integers(0, 4, n))
        skip = rng.random(n) < 0.2
        lists = np.full(max(old_start[-1], new_start[-1]), -1, dtype=np.int32)
        for i in range(n):
            lists[old_start[i]:old_start[i] + count[i]] = 100 * i + np.arange(count[i])
        _move_rows(lists, old_start, count, new_start, skip)
        for i in range(n):
            if not skip[i]:
                assert lists[new_start[i]:new_start[i] + count[i]].tolist() == \
                    (100 * i + np.arange(count[i])).tolist(), (trial, i)
    pos, h = _random_state(3, 600, seed=9)
    rows = {}
    for hold_a_reference in (False, True):
        nl = NeighbourList(pos.shape[0], skin=0.1)
        nl.update(pos, h, 3)
        held = nl.neighbours if hold_a_reference else None    # forces the copy
        same_object = id(nl.neighbours)
        before = [nl.row(i).copy() for i in range(pos.shape[0])]
        nl._widen_rows(nl.neighbour_count + 7, np.zeros(0, dtype=np.bool_))
        if hold_a_reference:
            assert nl.neighbours is not held            # copied into a new array
        else:
            assert id(nl.neighbours) == same_object     # resized in place
        assert (row_capacity(nl.neighbour_start) >= nl.neighbour_count + 7).all()
        rows[hold_a_reference] = [nl.row(i).copy() for i in range(pos.shape[0])]
        assert all(np.array_equal(a, b) for a, b in zip(before, rows[hold_a_reference]))
    assert all(np.array_equal(a, b) for a, b in zip(rows[False], rows[True]))


def test_rows_follow_their_lists_so_one_crowded_particle_costs_only_its_own_row():
    # a fixed-width layout gave every particle the row of the fullest one: in the 1e6
    # Fig. 4 collision a few hot particles with ~800 candidates made all rows 985 wide
    # (3.9 GB). Rows sized to their own lists: one particle with a huge h (seeing ~all
    # others) takes a long row, the rest keep short ones, and the memory follows the
    # pairs; when it shrinks back, the next build shrinks its row too.
    from sph.neighbours import ROW_HEADROOM, ROW_SLACK, row_capacity
    pos = np.random.default_rng(8).random((1500, 3))       # uniform: ~10 neighbours each
    h = np.full(pos.shape[0], 0.05)
    nl = NeighbourList(pos.shape[0], skin=0.1)
    nl.update(pos, h, 3)
    typical = nl.slots
    h_big = h.copy()
    h_big[7] = 2.0                                   # its support covers the whole box
    nl.build(pos, h_big, 3)
    _check_lists(nl, pos, h_big)
    assert nl.neighbour_count[7] == pos.shape[0] - 1
    cap = row_capacity(nl.neighbour_start)
    expected = (nl.neighbour_count * ROW_HEADROOM).astype(np.int64) + ROW_SLACK
    assert np.array_equal(cap, expected)
    # every other particle gained at most the one entry (particle 7) in its row
    others = np.arange(pos.shape[0]) != 7
    assert nl.slots - typical < 1.3 * pos.shape[0] + 2 * ROW_HEADROOM * pos.shape[0]
    assert cap[others].max() < 0.1 * cap[7]
    nl.build(pos, h, 3)
    _check_lists(nl, pos, h)
    assert nl.slots == typical


def test_lists_grown_by_repairs_are_rebuilt(monkeypatch):
    # a clump sweeps through the body (a projectile): it stays in the lists of the particles
    # it has passed, which the repairs do not search again; once the lists hold
    # MAX_LIST_GROWTH more entries than after the last build, the next update rebuilds all,
    # which drops them (and every pair is listed throughout). The threshold is lowered to
    # 1 % so that a small body shows it.
    from sph import neighbours
    monkeypatch.setattr(neighbours, "MAX_LIST_GROWTH", 0.01)
    pos, h = _random_state(3, 1000, seed=5)
    h = np.full_like(h, 0.06)
    nl = NeighbourList(pos.shape[0], skin=0.1)
    nl.update(pos, h, 3)
    clump = np.argsort(np.linalg.norm(pos - np.array([0.05, 0.5, 0.5]), axis=1))[:30]
    rebuilt_grown = 0
    for _ in range(20):
        pos = pos.copy()
        pos[clump, 0] += 0.3 * h[clump]
        grown = nl.neighbour_count.sum() > 1.01 * nl._entries_at_build
        builds = nl.builds
        assert nl.update(pos, h, 3) is True
        if grown:
            rebuilt_grown += 1
            assert nl.builds == builds + 1, "grown lists were repaired, not rebuilt"
            assert nl.neighbour_count.sum() == nl._entries_at_build
        else:
            assert nl.builds == builds, "lists rebuilt although they had not grown"
        _check_lists(nl, pos, h)
    assert rebuilt_grown >= 2 and nl.repairs >= 10


def test_skin_repairs_restore_exactly_from_a_checkpoint():
    # the checkpoint holds the lists in use and every particle's record; restoring them
    # gives the identical lists (same entries in the same order), as a bitwise resume
    # needs, without a rebuild
    pos, h = _random_state(3, 900, seed=4)
    nl = NeighbourList(pos.shape[0], skin=0.15)
    nl.update(pos, h, 3)
    rng = np.random.default_rng(2)
    for _ in range(4):
        jumpers = rng.choice(pos.shape[0], size=9, replace=False)
        pos[jumpers, 1] += 0.5 * SUPPORT * h[jumpers]
        h[jumpers[:3]] *= 1.3                                   # h growth alone also counts
        nl.update(pos, h, 3)
    assert nl.repairs == 4 and nl.builds == 1
    state = nl.checkpoint_state()
    packed = np.asarray(state["lists"])
    assert packed.size == nl.neighbour_count.sum()   # packed: no empty slots
    # a checkpoint streams the packed lists a block of rows at a time: the same entries
    state["lists"].ROWS_PER_BLOCK = 37
    blocks = list(state["lists"].blocks())
    assert len(blocks) > 1 and np.array_equal(np.concatenate(blocks), packed)
    again = NeighbourList(pos.shape[0], skin=0.15)
    again.restore_state(state, 3)
    assert again.builds == 0 and again.update(pos, h, 3) is False
    assert np.array_equal(again.neighbour_count, nl.neighbour_count)
    assert np.array_equal(again.neighbour_start, nl.neighbour_start)   # the same rows
    for i in range(pos.shape[0]):
        assert np.array_equal(again.row(i), nl.row(i))
    # and both go on identically
    pos[0, 2] += SUPPORT * h[0]
    assert nl.update(pos, h, 3) and again.update(pos, h, 3)
    assert np.array_equal(again.row(0), nl.row(0))


def test_a_checkpoint_of_fixed_width_lists_restores_into_rows_sized_to_them():
    # checkpoints written before the rows followed their lists hold one capacity (in the
    # 1e6 run 985 for 75 entries): such a run resumes with the same lists in rows sized
    # as a build sizes them
    from sph.neighbours import ROW_HEADROOM, ROW_SLACK, row_capacity
    pos, h = _random_state(3, 600, seed=9)
    nl = NeighbourList(pos.shape[0], skin=0.1)
    nl.update(pos, h, 3)
    state = nl.checkpoint_state()
    del state["start"]
    state["capacity"] = np.array(10 * int(nl.neighbour_count.max()))
    again = NeighbourList(pos.shape[0], skin=0.1)
    again.restore_state(state, 3)
    assert np.array_equal(row_capacity(again.neighbour_start),
                          (nl.neighbour_count * ROW_HEADROOM).astype(np.int64) + ROW_SLACK)
    for i in range(pos.shape[0]):
        assert np.array_equal(again.row(i), nl.row(i))
    assert again.update(pos, h, 3) is False
