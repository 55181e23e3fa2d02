"""From a parsed prompt and the scan's environment to a shot list.

Names the prompt uses (rooms, objects, groups, places the building may
lack) are resolved against the rooms the scan shows; a prompt, or a clause,
that names nothing is matched by meaning: its words go through the shipped
sentence encoder (all-MiniLM-L6-v2) and are compared with the knowledge
table's sentences about what each room is for, who uses it and how it
feels.  Everything the person cannot get is said: missing subjects by name
(and what the building has instead), contradictions (the later clause
wins), words the director could not use.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.director.knowledge import ROOM_GROUPS, ROOMS, object_kind, passages, room_kind, usually_in
from acdc_drake.director.parsing import STOPWORDS, Mention, ParsedPrompt, english_words, parse
from acdc_drake.director.shots import HOLD_S, Shot, ShotList, Subject, describe

# A clause is understood by meaning when its best knowledge sentence is at
# least this similar (cosine, MiniLM); unrelated requests ("what's the
# weather like") stay below it.
MEANING_FLOOR = 0.40
# Rooms within this much of the best match are chosen with it: a role or a
# mood often fits two rooms about equally ("an inspector": kitchen and
# storage).
MEANING_MARGIN = 0.06
MAX_MEANING_ROOMS = 3
# A room kind's match is the mean of its two best sentences: one sentence
# that shares a word with the prompt ("stay the night" for "date night")
# does not outweigh a room that fits it in several ways.
MEANING_TOP = 2
# Under "a tour", a role or activity narrows the rooms when it is at least
# this similar; a mood alone ("modern") styles the whole tour instead.
ROLE_FLOOR = 0.45
# A clause beside named subjects adds a room by meaning only when it clearly
# says what happens there ("then where they'd sleep").
CLAUSE_ROLE_FLOOR = 0.5
# An object named in a room that usually holds it ("the bathroom with the
# tub") is filmed there when its best frames reach this similarity; the
# environment's own threshold for objects named alone is stricter.
CONTEXT_OBJECT_MIN = 0.30
# A prompt that names nothing and fits no room asks for a styled tour of the
# whole building when it reads this much like talk of a video's look and
# feel (knowledge.STYLE_SENTENCES); with a word that asks for a video or
# names the building ("show how modern it is") a lower similarity will do.
# Requests that are not about a video ("tell me a joke", "play some music")
# stay below both.
STYLE_FLOOR, STYLE_FLOOR_WITH_VIDEO_WORD = 0.36, 0.27
# A mood of the whole building ("a cosy video of the home") is shown in at
# least this many rooms, and in every room it fits within the margin of the
# best: one room and a close-up of its window is not a video of a house.
BUILDING_MOOD_MIN_ROOMS = 3
BUILDING_MOOD_MARGIN = 0.10
# Things a second view of a room is not about: a close-up of a window or a
# rug says nothing of the room; a pan across it does.
BACKDROP_OBJECTS = frozenset({"window", "rug", "mirror", "painting", "clock", "lamp", "plant"})
# Texts whose embeddings MeaningModel keeps before starting afresh.
EMBEDDING_MEMO_SIZE = 4096
# Total video lengths (s) that set the pace when no pace word does.
QUICK_BELOW_S, SLOW_ABOVE_S = 45.0, 90.0
# Style words the encoder's captions use; passed through to descriptions.
STYLE_WORDS = ("modern", "contemporary", "rustic", "cosy", "cozy", "bright", "spacious", "classic", "elegant",
               "scandinavian", "bistro", "luxurious", "minimalist", "warm", "compact")


class MeaningModel:
    """The sentence encoder and the embedded knowledge sentences."""

    def __init__(self, embed=None):
        self._embed = embed  # texts -> (N, D) unit rows; None: all-MiniLM-L6-v2
        self._uses_shipped_encoder = embed is None
        self.passages = passages()
        self._P = None
        self._style = None  # embeddings of knowledge.STYLE_SENTENCES, on first use
        self._rows: dict[str, np.ndarray] = {}  # text -> embedding, for repeated queries

    def embed(self, texts: list[str]) -> np.ndarray:
        """Unit rows of `texts`; a prompt's queries are scored several times
        (all facets, roles, the building's mood), so rows are kept."""
        if self._embed is None:
            self._embed = _shared_tower().features
        texts = list(texts)
        new = [t for t in dict.fromkeys(texts) if t not in self._rows]
        if new:
            if len(self._rows) > EMBEDDING_MEMO_SIZE:
                self._rows.clear()
            self._rows.update(zip(new, np.asarray(self._embed(new), dtype=np.float32)))
        if not texts:
            return np.asarray(self._embed([]), dtype=np.float32)
        return np.stack([self._rows[t] for t in texts])

    @property
    def passage_embeddings(self) -> np.ndarray:
        if self._P is None:
            texts = [p.text for p in self.passages]
            if self._uses_shipped_encoder:
                from acdc_drake.director.knowledge_embeddings import knowledge_embeddings

                self._P = knowledge_embeddings(texts, self.embed)
            else:
                self._P = self.embed(texts)
        return self._P

    def room_scores(self, texts: list[str], kinds: list[str], facets: tuple[str, ...] | None = None,
                    top: int = 1) -> np.ndarray:
        """(len(texts), len(kinds)): similarity of each text to the sentences
        about each room kind, the mean of its `top` best.  A sentence about
        a kind the building lacks speaks for the kind that stands in for it
        ("a candlelit dinner" in the dining room is the open living area's
        where there is no dining room)."""
        q = self.embed(texts)
        sims = q @ self.passage_embeddings.T
        cols: list[list[int]] = [[] for _ in kinds]
        for j, p in enumerate(self.passages):
            if facets is not None and p.facet not in facets:
                continue
            kind = p.room if p.room in kinds else next((a for a in room_kind(p.room).stand_ins if a in kinds), None)
            if kind is not None:
                cols[kinds.index(kind)].append(j)
        out = np.full((len(texts), len(kinds)), -1.0, dtype=np.float32)
        for k, js in enumerate(cols):
            if js:
                best = -np.sort(-sims[:, js], axis=1)[:, :top]
                out[:, k] = best.mean(axis=1)
        return out


def _shared_tower():
    # The NumPy forward pass: no sentence-transformers import, so a prompt
    # is read in a fraction of a second from a cold start.
    from acdc_drake.perception.minilm import shared_encoder

    return shared_encoder()


@lru_cache(maxsize=1)
def default_meaning_model() -> MeaningModel:
    return MeaningModel()


@dataclass
class _Pick:
    subject: Subject
    mention: Mention | None
    index: int  # mention order, for the person's order


class Grounder:
    def __init__(self, environment, meaning: MeaningModel | None = None):
        self.env = environment
        self.meaning = meaning or default_meaning_model()
        self.kinds = {}
        self.role_instance = ""
        for r in environment.rooms:
            self.kinds.setdefault(r.kind, []).append(r)

    # ---- what the building has -------------------------------------------------
    def has_list(self) -> str:
        rooms = ", ".join(r.name for r in self.env.rooms) or "no recognisable rooms"
        objs = sorted({o for r in self.env.rooms for o in r.objects})
        return rooms + (f"; objects: {', '.join(objs[:12])}" if objs else "")

    def rooms_of_kind(self, kind: str) -> list:
        if kind in self.kinds:
            return list(self.kinds[kind])
        for alt in room_kind(kind).stand_ins:
            if alt in self.kinds:
                return list(self.kinds[alt])
        return []

    def _pick_instance(self, m: Mention, rooms: list, used: dict, previous_room) -> list:
        if m.plural or len(rooms) == 1:
            return rooms
        if m.instance in ("largest", "smaller"):
            # "the master bedroom": the one that looks most like it to the
            # encoder (or the largest); "the guest room": another one.
            main = max(rooms, key=lambda r: (r.variant_scores.get("master", 0.0), r.area_m2))
            return [main] if m.instance == "largest" else [r for r in rooms if r is not main][:1]
        if m.instance == "attached" and previous_room is not None:
            return [min(rooms, key=lambda r: self.env.distance(previous_room, r))]
        if m.instance in ("second", "third", "other"):
            taken = used.get(rooms[0].kind, [])
            rest = [r for r in rooms if r.name not in taken]
            if m.instance == "third" and len(rooms) >= 3:
                return [rooms[2]]
            return [rest[0] if rest else rooms[min(1, len(rooms) - 1)]]
        taken = used.get(rooms[0].kind, [])
        rest = [r for r in rooms if r.name not in taken]
        if self.role_instance and not taken:
            return self._guest_room(rooms)
        return [rest[0] if rest else rooms[0]]

    def _guest_room(self, rooms: list) -> list:
        """Of several rooms of one kind, the one a guest or a child gets:
        not the one that looks most like the master."""
        if len(rooms) < 2 or len({r.kind for r in rooms}) > 1:
            return rooms[:1]
        main = max(rooms, key=lambda r: (r.variant_scores.get("master", 0.0), r.area_m2))
        return [r for r in rooms if r is not main][:1]

    def rooms_with_object(self, obj: str, plural: bool = False) -> list:
        """Rooms that show the object, those where such things usually are
        first.  Named by the person, weaker evidence is enough to find it;
        asked for in the plural ("the sinks"), every room of a kind that
        usually has one counts once the scan shows it somewhere."""
        listed = [r for r in self.env.rooms if obj in r.objects]
        sim, where = self.env.object_evidence.get(obj, (0.0, []))
        found = listed + [r for r in (self.env.room(n) for n in where) if r is not None and r not in listed]
        if found and "*" not in object_kind(obj).rooms:
            # Seen somewhere: the rooms where such things usually are hold
            # it too (the frames that see a dining table best may be taken
            # from the doorway of the dining room).
            found += [r for r in self.env.rooms if r not in found and usually_in(obj, r.kind)]
            if not plural:
                usual = [r for r in found if usually_in(obj, r.kind)]
                found = usual or found
        return sorted(found, key=lambda r: (not usually_in(obj, r.kind), r not in listed))

    # ---- the shot list -----------------------------------------------------------
    def ground(self, parsed: ParsedPrompt, max_shots: int = 10, num_shots: int = 0) -> ShotList:
        if not parsed.text.strip() or not re.search(r"[a-z0-9]", parsed.text):
            raise AcdcInputError("prompt: is empty or has no words; describe the video you want, e.g. 'a tour of the kitchen'")
        warnings = list(parsed.warnings)
        self.role_instance = parsed.role_instance
        for typo, fix in parsed.corrections:
            warnings.append(f"prompt: read {typo!r} as {fix!r}")
        mentions = parsed.mentions
        missing: list[str] = []
        picks: list[_Pick] = []
        excluded_rooms: dict[str, int] = {}  # room instance -> mention index that excluded it
        excluded_objects: dict[str, int] = {}
        used: dict[str, list[str]] = {}
        previous_room = None
        everything_excluded = parsed.nothing
        if parsed.off_topic:
            raise AcdcInputError(
                f"prompt: {parsed.original.strip()!r} asks for something other than a video of this building; "
                f"describe the video you want, e.g. 'a tour of the house' or 'show the {self.env.rooms[0].name if self.env.rooms else 'kitchen'}'")
        said: dict[str, str] = {}  # the person's words for a missing place ("hot tub", not "sauna")
        for i, m in enumerate(mentions):
            if m.kind == "building":
                if m.negated and m.canonical in ("rooms", "spaces"):
                    everything_excluded = True
                continue
            if m.kind == "absent":
                missing.append(m.canonical)
                said.setdefault(m.canonical, m.text)
                continue
            rooms: list = []
            obj = ""
            if m.kind == "room":
                found = self.rooms_of_kind(m.canonical)
                if not found:
                    missing.append(m.canonical)
                    said.setdefault(m.canonical, m.text)
                    continue
                rooms = found if m.negated else self._pick_instance(m, found, used, previous_room)
                wanted = {"second": 2, "other": 2, "third": 3}.get(m.instance, 1)
                if not m.negated and len(found) < wanted:
                    warnings.append(f"prompt: the scan shows {len(found)} {m.canonical}"
                                    f"{'s' if len(found) > 1 else ''}, not a {m.instance} one; filming the "
                                    f"{rooms[0].name}")
            elif m.kind == "group":
                rooms = [r for k in ROOM_GROUPS[m.canonical] for r in self.kinds.get(k, [])]
                if not rooms:
                    missing.append(m.canonical)
                    continue
            elif m.kind == "object":
                with_obj = self.rooms_with_object(m.canonical, plural=m.plural)
                if m.room_context is not None:
                    ctx = self.rooms_of_kind(m.room_context.canonical)
                    ctx = self._pick_instance(m.room_context, ctx, used, previous_room) if ctx else []
                    inside = [r for r in ctx if r in with_obj]
                    # Named in a room that usually holds it, faint evidence will do.
                    sim, _ = self.env.object_evidence.get(m.canonical, (0.0, []))
                    usual = [r for r in ctx if usually_in(m.canonical, r.kind) and sim >= CONTEXT_OBJECT_MIN]
                    if inside or usual:
                        rooms, obj = inside or usual, m.canonical
                    elif ctx:
                        warnings.append(f"prompt: the scan shows no {m.canonical} in the {ctx[0].name}; "
                                        f"filming the {ctx[0].name}")
                        rooms = ctx
                    else:
                        missing.append(m.room_context.canonical)
                        said.setdefault(m.room_context.canonical, m.room_context.text)
                        continue
                elif with_obj:
                    # The room named just before it in the sentence, if it has one.
                    near = [r for r in with_obj if previous_room is not None and r.name == previous_room.name
                            and usually_in(m.canonical, r.kind)]
                    rooms = with_obj if (m.plural or m.negated) else (near or with_obj)[:1]
                    if not (m.plural or m.negated or near) and self.role_instance:
                        # "where the kid would go to bed": the bed of the guest room.
                        rooms = self._guest_room([r for r in with_obj if r.kind == with_obj[0].kind])
                    obj = m.canonical
                else:
                    missing.append(m.canonical)
                    said.setdefault(m.canonical, m.text)
                    continue
            if m.negated:
                for r in rooms:
                    if obj:
                        excluded_objects[obj] = i
                    else:
                        excluded_rooms[r.name] = i
                continue
            for r in rooms:
                picks.append(_Pick(Subject(r.name, obj), m, i))
                used.setdefault(r.kind, []).append(r.name)
            if m.kind == "room":
                previous_room = rooms[-1]
            elif rooms:
                previous_room = rooms[-1]

        # Contradictions: a room both asked for and ruled out goes with the later clause.
        kept: list[_Pick] = []
        for p in picks:
            ex = excluded_rooms.get(p.subject.room)
            if ex is not None and not p.subject.object:
                if ex > p.index:
                    warnings.append(f"prompt: the {p.subject.room} is both asked for and ruled out; "
                                    "following the later clause, leaving it out")
                    continue
                warnings.append(f"prompt: the {p.subject.room} is both ruled out and asked for; "
                                "following the later clause, filming it")
                del excluded_rooms[p.subject.room]
            if p.subject.object and p.subject.object in excluded_objects:
                continue
            kept.append(p)
        picks = kept
        # Exclusivity ("only the kitchen") against a later addition ("and the bedroom too").
        exclusive_clauses = [k for k, c in enumerate(parsed.clauses) if c.exclusive]
        if exclusive_clauses:
            first_excl = exclusive_clauses[0]
            later = [p for p in picks if p.mention is not None and p.mention.clause > first_excl
                     and not any(p.mention.clause == k for k in exclusive_clauses)]
            if later:
                warnings.append(f"prompt: 'only' is followed by more subjects ({', '.join(p.subject.text()[4:] for p in later)}); "
                                "following the later clause, filming them too")

        # Ruling rooms out without naming any to film means "the rest".
        tour = parsed.strong_tour or (not picks and bool(excluded_rooms or excluded_objects or everything_excluded))
        meaning_used = False
        content_clauses = self._content_clauses(parsed)
        if picks and not tour:
            # A clause that names nothing but says what happens somewhere
            # ("then where they'd sleep") adds that room in its place.
            # Words beside a name say it too when they clearly name what
            # happens in another room ("where she'll sleep and shower").
            named_kinds = {self.env.room(p.subject.room).kind for p in picks if self.env.room(p.subject.room)}
            for c_index, c in enumerate(parsed.clauses):
                one = _only_clause(parsed, c_index)
                texts = self._content_clauses(one, without_names=True)
                beside = not texts
                if beside:
                    texts = [t for t in self._content_clauses(one, words_only=True) if len(t) > 3]
                if not texts:
                    continue
                rooms, _ = self._by_meaning(texts, roles_only=True, floor=CLAUSE_ROLE_FLOOR, top_kinds=1)
                if beside:
                    rooms = [n for n in rooms if self.env.room(n).kind not in named_kinds]
                if rooms:
                    meaning_used = True
                    order_index = max([i for i, m in enumerate(mentions) if m.clause <= c_index - (not beside)],
                                      default=-1) + 0.5
                    for name in rooms:
                        if name not in excluded_rooms:
                            picks.append(_Pick(Subject(name), None, order_index))
            picks.sort(key=lambda p: p.index)
        if not picks and not tour and missing:
            # Beside subjects the building lacks, only a clause that names
            # none of them and clearly says what happens somewhere adds a
            # room ("the sauna, then where we'd sleep"); the words around a
            # missing subject ("the grand piano") are not a request of their own.
            free = [k for k, c in enumerate(parsed.clauses)
                    if not any(mentions[i].kind in ("absent", "room", "object", "group") for i in c.mentions)]
            for c_index in free:
                texts = self._content_clauses(_only_clause(parsed, c_index), without_names=True)
                rooms, _ = self._by_meaning(texts, roles_only=True, floor=CLAUSE_ROLE_FLOOR, top_kinds=1) \
                    if texts else ([], 0.0)
                if rooms:
                    meaning_used = True
                    picks += [_Pick(Subject(name), None, len(mentions)) for name in rooms if name not in excluded_rooms]
        elif not picks and not tour and content_clauses:
            rooms, _ = self._by_meaning(content_clauses, roles_only=parsed.weak_tour, sentence=parsed.text)
            if parsed.building and not parsed.weak_tour:
                rooms = self._building_mood(content_clauses, parsed, rooms)
            if rooms:
                meaning_used = True
                for name in rooms:
                    picks.append(_Pick(Subject(name), None, len(mentions)))
        if not picks and not tour and (parsed.weak_tour or parsed.building) and not missing:
            tour = True
        if not picks and not tour and not missing and not excluded_rooms and is_style_request(parsed, self.meaning):
            tour = True
            meaning_used = True
            warnings.append("prompt: names no room and fits none better than the rest; filming every room "
                            "in the style asked for")
        if content_clauses and not meaning_used:
            # Words of a tour's mood ("modern", "cosy") are used as its style.
            meaning_used = self._understood(self._content_clauses(parsed, words_only=True))
        if tour and not everything_excluded:
            have = {p.subject.room for p in picks if not p.subject.object}
            for r in self.env.rooms:
                if r.name not in excluded_rooms and r.name not in have:
                    picks.append(_Pick(Subject(r.name), None, len(mentions)))

        if missing:
            # One name per missing thing: "swimming pool" and "pool" are one.
            names = [said.get(n, n) for n in dict.fromkeys(missing)]
            if not picks:
                raise AcdcInputError(
                    f"prompt: this building has no {_and(names)}; the scan shows {self.has_list()}: ask for one of those"
                )
            warnings.append(f"prompt: this building has no {_and(names)}; filming the rest")
        if not picks:
            if everything_excluded or excluded_rooms:
                raise AcdcInputError(
                    f"prompt: {parsed.original.strip()!r} rules out every room the scan shows ({self.has_list()}); "
                    "leave at least one in")
            unknown = self._unused_words(parsed, meaning_used)
            raise AcdcInputError(
                f"prompt: {parsed.original.strip()!r} asks for nothing this building's scan shows"
                + (f" (words not understood: {', '.join(unknown)})" if unknown else "")
                + f"; it has {self.has_list()}: name a room or an object, or ask for a tour"
            )
        for w in self._unused_words(parsed, meaning_used):
            warnings.append(f"prompt: could not use the word {w!r}")

        shots = self._shots(parsed, picks, max_shots, num_shots or parsed.count, warnings)
        excluded = list(excluded_rooms) + list(excluded_objects)
        return ShotList(shots, excluded, warnings, "person" if parsed.ordered else "free")

    # ---- meaning -------------------------------------------------------------------
    def _content_clauses(self, parsed: ParsedPrompt, without_names: bool = False,
                         words_only: bool = False) -> list[str]:
        """What each clause says beyond names and rules: its open-class words
        (or the clause itself when it has only one), the text matched by
        meaning.  `without_names`: only clauses that name nothing."""
        out = []
        for c in parsed.clauses:
            if without_names and any(parsed.mentions[i].kind in ("room", "object", "group", "absent")
                                     for i in c.mentions):
                continue
            words = [w for (s, e, w), u in zip(parsed.tokens, parsed.used)
                     if s >= c.start and e <= c.end and not u and w not in STOPWORDS and len(w) > 2]
            if words:
                out.append(" ".join(words) if len(words) >= 2 or words_only else c.text)
        return out

    def _understood(self, texts: list[str]) -> bool:
        kinds = list(self.kinds) or [r.name for r in ROOMS]
        return bool(self.meaning.room_scores(texts, kinds).max() >= MEANING_FLOOR)

    def _by_meaning(self, texts: list[str], roles_only: bool, floor: float = MEANING_FLOOR,
                    top_kinds: int = MAX_MEANING_ROOMS, sentence: str = "") -> tuple[list[str], float]:
        kinds = list(self.kinds)
        if not kinds:
            return [], 0.0
        queries = _meaning_queries(texts, sentence)
        scores = self.meaning.room_scores(queries, kinds, top=MEANING_TOP).max(axis=0)
        roles = self.meaning.room_scores(queries, kinds, ("activity", "people", "object"), top=MEANING_TOP).max(axis=0)
        best = float(scores.max())
        if best < floor:
            return [], best
        if roles_only:
            # "A tour for our customers": the role narrows the tour; "a tour
            # highlighting the modern design": the mood styles all of it.
            if float(roles.max()) < max(ROLE_FLOOR, floor):
                return [], float(roles.max())
            scores = roles
            best = float(scores.max())
        chosen = [kinds[k] for k in np.argsort(-scores) if scores[k] >= best - MEANING_MARGIN][:top_kinds]
        rooms = [r.name for k in chosen
                 for r in (self._guest_room(self.kinds[k]) if self.role_instance else self.kinds[k])]
        return rooms, best

    def _building_mood(self, texts: list[str], parsed: ParsedPrompt, rooms: list[str]) -> list[str]:
        """The rooms that show a mood of the whole building ("how spacious
        this house feels", "a cosy video of the home"); `rooms` are those
        `_by_meaning` chose.  A role or activity ("where you'd cook in this
        house") keeps them.  A mood of the building is more than its one
        best room: the rooms it fits within a wider margin, at least
        BUILDING_MOOD_MIN_ROOMS of them; a feeling of size is shown by the
        larger half of the rooms, by the area the map measures."""
        kinds = list(self.kinds)
        queries = _meaning_queries(texts, parsed.text)
        roles = self.meaning.room_scores(queries, kinds, ("activity", "people", "object"), top=MEANING_TOP)
        if rooms and float(roles.max()) >= ROLE_FLOOR:
            return rooms
        candidates = [r for r in self.env.rooms if r.area_m2 > 0]
        if self._asks_for_size(parsed) and len(candidates) >= 2:
            by_area = sorted(candidates, key=lambda r: -r.area_m2)
            keep = max(BUILDING_MOOD_MIN_ROOMS, (len(by_area) + 1) // 2)
            return [r.name for r in by_area[:keep]]
        if not rooms:
            return []  # nothing fits: a tour of every room
        scores = self.meaning.room_scores(queries, kinds, top=MEANING_TOP).max(axis=0)
        best = float(scores.max())
        out: list[str] = []
        for k in np.argsort(-scores):  # best kind first
            if scores[k] < best - BUILDING_MOOD_MARGIN and len(out) >= BUILDING_MOOD_MIN_ROOMS:
                break
            out += [r.name for r in self.kinds[kinds[k]] if r.name not in out]
        return out or rooms

    @staticmethod
    def _asks_for_size(parsed: ParsedPrompt) -> bool:
        """The prompt says how large the place should feel."""
        from acdc_drake.director.knowledge import SIZE_WORDS

        return re.search(rf"(?<![a-z])(?:{SIZE_WORDS})(?![a-z])", parsed.text) is not None

    def _unused_words(self, parsed: ParsedPrompt, meaning_used: bool) -> list[str]:
        out = []
        content = set()
        if meaning_used:
            for c in parsed.clauses:
                content.update(range(c.start, c.end))
        for (s, e, w), u in zip(parsed.tokens, parsed.used):
            if u or w in STOPWORDS or len(w) < 3 or s in content:
                continue
            if w not in out:
                out.append(w)
        return out

    # ---- shots ---------------------------------------------------------------------
    def _shots(self, parsed: ParsedPrompt, picks: list[_Pick], max_shots: int, count: int, warnings) -> list[Shot]:
        pace_default = parsed.global_pace
        if not pace_default and parsed.duration_s > 0:
            per_video = parsed.duration_s
            pace_default = "quick" if per_video <= QUICK_BELOW_S else "slow" if per_video >= SLOW_ABOVE_S else "normal"
        pace_default = pace_default or "normal"
        style = [w for w in STYLE_WORDS if re.search(rf"(?<![a-z]){w}(?![a-z])", parsed.text)]
        vibe = " and ".join(style[:2])
        # One shot per distinct subject.
        seen, unique = set(), []
        for p in picks:
            key = (p.subject.room, p.subject.object, p.mention.shot if p.mention else "")
            if key not in seen:
                seen.add(key)
                unique.append(p)
        picks = unique
        shots = []
        for p in picks:
            m = p.mention
            shot_type = (m.shot if m and m.shot else "") or ("close" if p.subject.object else "establishing")
            pace = m.pace if m and m.pace else pace_default
            if parsed.global_pace and m is not None and m.pace and m.pace != parsed.global_pace and \
                    any(c.pace for c in parsed.clauses[m.clause + 1:]):
                warnings.append(f"pace: {m.pace} for {p.subject.text()[4:]} and then {parsed.global_pace} for the "
                                f"video; following the later, {parsed.global_pace}")
                pace = parsed.global_pace
            shots.append(Shot([p.subject], shot_type, pace, HOLD_S[pace], 0, "free", ""))
        order_keys = self._order_keys(parsed, picks)
        if parsed.ordered:
            idx = self._person_order(picks, order_keys)
            shots = [shots[i] for i in idx]
        if count and count < len(shots):
            warnings.append(f"prompt: asks for {count} shots; keeping the first {count} of {len(shots)}")
            shots = shots[:count]
        target = max(count, 2)
        # A flight needs two distinct views: add a second look at the same subject.
        k = 0
        while len(shots) < target and k < 2 * target:
            base = shots[k % len(shots)]
            room = self.env.room(base.room)
            objs = [o for o in (room.objects if room else []) if all(o != s.subjects[0].object for s in shots)
                    and o not in BACKDROP_OBJECTS]
            if objs:
                extra = Shot([Subject(base.room, objs[0])], "close", base.pace, base.hold_s, 0, "free", "")
            else:
                extra = Shot([Subject(base.room)], "pan" if base.shot_type != "pan" else "establishing",
                             base.pace, base.hold_s, 0, "free", "")
            shots.append(extra)
            k += 1
        if len(shots) > max_shots:
            warnings.append(f"prompt: {len(shots)} shots asked for; keeping {max_shots} (director.max_waypoints)")
            shots = shots[:max_shots]
        for pos, s in enumerate(shots):
            s.position = pos
            s.order = "person" if parsed.ordered else "free"
            room = self.env.room(s.room)
            s.description = describe(s.shot_type, s.subjects[0], room.objects if room else [], vibe)
        return shots

    @staticmethod
    def _order_keys(parsed: ParsedPrompt, picks: list[_Pick]) -> list[tuple]:
        keys = []
        for n, p in enumerate(picks):
            m = p.mention
            anchor = 1
            ordinal = 0
            if m is not None:
                anchor = 0 if m.anchor == "first" else 2 if m.anchor == "last" else 1
                ordinal = m.ordinal
            keys.append((anchor, ordinal if ordinal else 0, p.index, n))
        return keys

    @staticmethod
    def _person_order(picks: list[_Pick], keys: list[tuple]) -> list[int]:
        # Ordinals ("first X, second Y") rank among themselves, anchors put
        # a subject at the start or the end, the rest keep the prompt's order.
        def key(n):
            anchor, ordinal, index, _ = keys[n]
            if ordinal:
                return (0 if anchor == 1 else anchor, ordinal, index)
            return (anchor, 0, index)

        order = sorted(range(len(picks)), key=key)
        # "A before B" / "A after B" move A next to B when the rest disagrees.
        for _ in range(len(order)):
            moved = False
            for n, p in enumerate(picks):
                m = p.mention
                if m is None or m.relation is None:
                    continue
                word, targets = m.relation
                target_picks = [k for k, q in enumerate(picks) if q.mention is not None and q.index in targets]
                if not target_picks:
                    continue
                pos = order.index(n)
                tpos = [order.index(t) for t in target_picks]
                if word == "before" and pos > min(tpos):
                    order.pop(pos)
                    order.insert(min(tpos), n)
                    moved = True
                elif word == "after" and pos < max(tpos):
                    order.pop(pos)
                    order.insert(max(tpos), n)
                    moved = True
            if not moved:
                break
        return order


def is_style_request(parsed: ParsedPrompt, meaning: "MeaningModel") -> bool:
    """Whether a prompt that names nothing talks about how the video or the
    building should look and feel."""
    from acdc_drake.director.knowledge import STYLE_SENTENCES
    from acdc_drake.director.parsing import VIDEO_WORDS

    if parsed.off_topic or not parsed.text.strip():
        return False
    words = [w for (_, _, w), u in zip(parsed.tokens, parsed.used) if not u and w not in STOPWORDS and len(w) > 2]
    english = english_words()
    if not words or (english and not any(w in english or w.rstrip("s") in english for w in words)):
        return False
    if getattr(meaning, "_style", None) is None:
        meaning._style = meaning.embed(list(STYLE_SENTENCES))
    sims = meaning.embed([parsed.text]) @ meaning._style.T
    video_word = bool(re.search(rf"(?<![a-z])(?:{VIDEO_WORDS}|make it|feel|vibe|style)(?![a-z])", parsed.text)) \
        or parsed.building
    return float(sims.max()) >= (STYLE_FLOOR_WITH_VIDEO_WORD if video_word else STYLE_FLOOR)


def _meaning_queries(texts: list[str], sentence: str = "") -> list[str]:
    """Each clause's words, all of them together, and the prompt as the
    person wrote it (the encoder reads whole sentences best: "coming home
    after a long day" means more than its content words)."""
    return texts + ([" ".join(texts)] if len(texts) > 1 else []) + ([sentence] if sentence else [])


def _only_clause(parsed: ParsedPrompt, index: int) -> ParsedPrompt:
    from dataclasses import replace

    return replace(parsed, clauses=[parsed.clauses[index]])


def _and(names: list[str]) -> str:
    quoted = [f"{n!r}" for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]


def shot_list_for(prompt: str, environment, meaning: MeaningModel | None = None, max_shots: int = 10,
                  num_shots: int = 0) -> ShotList:
    """The offline director's shot list for `prompt` in `environment`."""
    if not isinstance(prompt, str) or not prompt.strip():
        raise AcdcInputError("prompt: is empty; describe the video you want, e.g. 'a tour of the kitchen'")
    return Grounder(environment, meaning).ground(parse(prompt), max_shots, num_shots)
