"""Read a Rerun blueprint back from an .rrd (or .rbl) as the viewer gets it: its containers
and views, and which logged entities each view shows. For tests of layout properties (tabs,
plots per tab, titles, what shares an axis) that hold whatever the numbers of the run."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import rerun.chunk as rc

# a plot title names its quantity, then its unit, within the first 24 characters
UNIT_FIRST = re.compile(r"^[^(]{1,20} \((m|mm|µm|rad|mrad|N|N m|J)\)")
TABS_KIND = 1  # ContainerBlueprint:container_kind of rrb.Tabs on the wire


@dataclass(frozen=True)
class View:
    name: str
    origin: str
    kind: str  # class identifier: "TimeSeries", "3D", ...
    queries: tuple[str, ...]

    def shows(self, entity: str) -> bool:
        """Whether the view's contents take this entity (``/a/b``): ``$origin/**``-style
        subtree queries and exact paths, no exclusions (the project's blueprints use no others)."""
        for q in self.queries:
            q = q.replace("$origin", self.origin.rstrip("/")).lstrip("+ ").strip()
            q = "/" + q.lstrip("/")
            if q.endswith("/**") and (entity == q[:-3] or entity.startswith(q[:-2])):
                return True
            if entity == q:
                return True
        return False


@dataclass(frozen=True)
class Container:
    name: str | None
    kind: int
    contents: tuple[str, ...]  # "view/<id>" or "container/<id>"


@dataclass(frozen=True)
class Tree:
    views: dict[str, View]  # "view/<id>" -> view
    containers: dict[str, Container]  # "container/<id>" -> container

    def tabs(self) -> list[Container]:
        """Every tab of every Tabs container, in order."""
        return [self.containers[c] for t in self.containers.values() if t.kind == TABS_KIND for c in t.contents]

    def views_under(self, container: Container) -> list[View]:
        out: list[View] = []
        for item in container.contents:
            out += [self.views[item]] if item in self.views else self.views_under(self.containers[item])
        return out

    def time_series(self) -> list[View]:
        return [v for v in self.views.values() if v.kind == "TimeSeries"]


def read_tree(path: Path) -> Tree:
    reader = rc.RrdReader(path)
    fields: dict[str, dict[str, object]] = {}
    for chunk in reader.store(store=reader.blueprints()[0]).stream().to_chunks():
        batch = chunk.to_record_batch()
        row = fields.setdefault(chunk.entity_path.lstrip("/"), {})
        for name in batch.schema.names:
            if ":" not in name:  # row ids and the log_time / log_tick timelines
                continue
            value = batch.column(name).to_pylist()[-1]
            if value is not None:
                row[name] = value
    views, containers = {}, {}
    for entity, row in fields.items():
        if "ViewBlueprint:class_identifier" in row:
            query = fields.get(f"{entity}/ViewContents", {}).get("ViewContents:query", ["$origin/**"])
            views[entity] = View(
                name=row.get("ViewBlueprint:display_name", [""])[0],  # type: ignore[index]
                origin=row.get("ViewBlueprint:space_origin", ["/"])[0],  # type: ignore[index]
                kind=row["ViewBlueprint:class_identifier"][0],  # type: ignore[index]
                queries=tuple(q for line in query for q in str(line).splitlines() if q.strip()),  # type: ignore[union-attr]
            )
        elif "ContainerBlueprint:container_kind" in row:
            name = row.get("ContainerBlueprint:display_name")
            containers[entity] = Container(
                name=name[0] if name else None,  # type: ignore[index]
                kind=int(row["ContainerBlueprint:container_kind"][0]),  # type: ignore[index]
                contents=tuple(row.get("ContainerBlueprint:contents", [])),  # type: ignore[arg-type]
            )
    return Tree(views, containers)
