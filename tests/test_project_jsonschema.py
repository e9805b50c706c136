"""The project file's pydantic model, its JSON Schema export, and one shared vocabulary.

The schema must accept every project shipped (examples and valid fixtures) and reject what
the loader rejects for structural reasons; the CLI's choices, the schema's enums and the
loader must all read the same names from ``shaderworks.vocabulary``.
"""

from __future__ import annotations

import argparse
import json
import sys
import textwrap
from pathlib import Path
from typing import Any, get_args

import jsonschema
import pydantic
import pytest

from shaderworks import names, vocabulary
from shaderworks.cli.main import build_parser, main
from shaderworks.errors import InputError, ProjectError
from shaderworks.project import PROJECT_FILE, ProjectFile, json_schema, load_project
from shaderworks.project.schema import parse_toml

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob(f"*/{PROJECT_FILE}"))
FIXTURES = ROOT / "tests" / "fixtures" / "projects"
VALID_FIXTURES = ("ssao", "refraction")
# Fixtures whose mistake is in the file's structure, so a JSON Schema sees it too. The
# others (a missing file, a duplicate name, a pass reading a later target) only the loader
# can find.
STRUCTURALLY_BAD = ("bad_enum", "bad_size", "unknown_key")


def _toml(path: Path) -> dict[str, Any]:
    return tomllib.loads(path.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft202012Validator:
    schema = json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def _errors(validator: jsonschema.Draft202012Validator, data: object) -> list[str]:
    return [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(data)]


# -- the JSON Schema against the shipped projects --------------------------------------------


def test_there_are_examples_to_check() -> None:
    assert len(EXAMPLES) >= 20


@pytest.mark.parametrize("file", EXAMPLES, ids=lambda p: p.parent.name)
def test_schema_accepts_every_example(validator, file: Path) -> None:
    assert _errors(validator, _toml(file)) == []
    load_project(file)  # and the loader agrees


@pytest.mark.parametrize("name", VALID_FIXTURES)
def test_schema_accepts_the_valid_fixtures(validator, name: str) -> None:
    assert _errors(validator, _toml(FIXTURES / name / PROJECT_FILE)) == []


@pytest.mark.parametrize("name", STRUCTURALLY_BAD)
def test_schema_rejects_the_structurally_bad_fixtures(validator, name: str) -> None:
    file = FIXTURES / name / PROJECT_FILE
    assert _errors(validator, _toml(file)), name
    with pytest.raises(ProjectError):
        load_project(file)


def test_every_fixture_is_classified() -> None:
    """A new fixture must be sorted into one of the groups above (or be a TOML error)."""
    known = set(VALID_FIXTURES) | set(STRUCTURALLY_BAD)
    known |= {"missing_file", "duplicate_pass", "input_later_pass", "input_own_target"}
    known |= {"toml_syntax"}
    assert {p.name for p in FIXTURES.iterdir() if p.is_dir()} == known


@pytest.mark.parametrize(
    ("toml", "where"),
    [
        ('[[passes]]\nfragment = "main.frag"\ndepthtest = true\n', ["passes", 0]),
        ('colour = 1\n[[passes]]\nfragment = "main.frag"\n', []),
        ('[project]\nnmae = "x"\n[[passes]]\nfragment = "main.frag"\n', ["project"]),
        ('[camera]\nzoom = 2\n[[passes]]\nfragment = "main.frag"\n', ["camera"]),
        ('[targets.g]\nformat = "rgba8"\n[[passes]]\nfragment = "main.frag"\n', ["targets", "g"]),
        ('[[passes]]\nfragment = "main.frag"\nmodel = { spin = 1 }\n', ["passes", 0, "model"]),
    ],
)
def test_schema_rejects_unknown_keys(validator, toml: str, where: list[object]) -> None:
    errors = list(validator.iter_errors(tomllib.loads(toml)))
    assert [list(e.absolute_path) for e in errors] == [where]
    assert "Additional properties are not allowed" in errors[0].message


def test_schema_rejects_wrong_types_and_ranges(validator) -> None:
    good = {"passes": [{"fragment": "main.frag"}]}
    assert _errors(validator, good) == []
    for bad in (
        {"passes": []},
        {},
        {"project": {"frames": "10"}, **good},
        {"project": {"size": [800, vocabulary.MAX_SIZE + 1]}, **good},
        {"passes": [{"fragment": "main.frag", "primitive": "triangle"}]},
        {"passes": [{"fragment": "main.frag", "geometry_vertices_out": 1025}]},
        {"targets": {"a.b": {}}, **good},
        {"targets": {"g": {"colors": {"n": "rgba32"}}}, **good},
        {"lights": [{"color": [1, 1, 1]}], **good},
    ):
        assert _errors(validator, bad), bad


def test_schema_has_descriptions_for_editors() -> None:
    schema = json_schema()
    assert schema["$schema"].endswith("2020-12/schema")
    defs = schema["$defs"]
    for name in ("ProjectInfo", "CameraTable", "LightTable", "TargetTable", "PassTable"):
        properties = defs[name]["properties"]
        missing = [key for key, value in properties.items() if not value.get("description")]
        assert missing == [], (name, missing)
    # TOML has no null: optional keys are left out, never "null"
    assert "null" not in json.dumps(schema)


# -- the export: Python and CLI --------------------------------------------------------------


def test_cli_prints_the_schema(capsys) -> None:
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == json_schema()


def test_cli_writes_the_schema_atomically(tmp_path: Path, capsys) -> None:
    out = tmp_path / "shaderworks.schema.json"
    out.write_text("old contents, much longer than nothing" * 100)
    assert main(["schema", "-o", str(out)]) == 0
    assert json.loads(out.read_text(encoding="utf-8")) == json_schema()
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]  # no temp file left
    assert str(out) in capsys.readouterr().out


def test_cli_schema_into_a_missing_folder_is_a_user_error(tmp_path: Path, capsys) -> None:
    assert main(["schema", "-o", str(tmp_path / "nope" / "s.json")]) == 2
    assert "no folder" in capsys.readouterr().err
    assert not (tmp_path / "nope").exists()


# -- the pydantic model ----------------------------------------------------------------------


def test_the_model_is_pydantic_and_forbids_extra_keys() -> None:
    with pytest.raises(pydantic.ValidationError) as info:
        ProjectFile.model_validate({"passes": [{"fragment": "a.frag", "depthtest": True}]})
    assert info.value.errors()[0]["type"] == "extra_forbidden"
    assert info.value.errors()[0]["loc"] == ("passes", 0, "depthtest")


def test_the_model_is_strict() -> None:
    with pytest.raises(pydantic.ValidationError):
        ProjectFile.model_validate({"project": {"frames": "10"}, "passes": [{"fragment": "a"}]})
    with pytest.raises(pydantic.ValidationError):
        ProjectFile.model_validate({"project": {"frames": 2.0}, "passes": [{"fragment": "a"}]})


def test_the_model_checks_cross_references_without_files() -> None:
    """Without a project folder in the context, files are not looked up; references are."""
    doc = ProjectFile.model_validate({"passes": [{"fragment": "not/here.frag"}]})
    assert doc.passes[0].stages == ("fragment",)
    with pytest.raises(pydantic.ValidationError, match="no pass draws into 'g'"):
        ProjectFile.model_validate(
            {"targets": {"g": {}}, "passes": [{"fragment": "a", "inputs": {"t": "g"}}]}
        )


def test_project_errors_come_from_pydantic_errors(tmp_path: Path) -> None:
    (tmp_path / "main.frag").write_text("// stub\n")
    (tmp_path / PROJECT_FILE).write_text(
        textwrap.dedent(
            """
            [project]
            frames = 0
            [[passes]]
            fragment = "main.frag"
            """
        )
    )
    with pytest.raises(ProjectError) as info:
        load_project(tmp_path)
    assert "project.frames: 0 is out of range; accepted: 1..1000000" in str(info.value)
    assert info.value.hint == "write e.g. frames = 60"
    # translated from pydantic's error (kept as the context, hidden from tracebacks)
    assert isinstance(info.value.__context__, pydantic.ValidationError)


# -- one vocabulary ---------------------------------------------------------------------------


def _action(parser: argparse.ArgumentParser, command: str, flag: str) -> argparse.Action:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return next(a for a in sub.choices[command]._actions if flag in a.option_strings)


def _project(tmp_path: Path, name: str, body: str, files: tuple[str, ...]) -> Path:
    folder = tmp_path / name
    folder.mkdir()
    for file in files:
        (folder / file).write_text("// stub\n")
    (folder / PROJECT_FILE).write_text(textwrap.dedent(body))
    return folder


def _schema_enum(name: str) -> list[str]:
    return json_schema()["$defs"][name]["enum"]


def test_every_primitive_is_in_the_schema_the_loader_and_the_cli(tmp_path: Path) -> None:
    parser = build_parser()
    assert _schema_enum("Primitive") == list(vocabulary.PRIMITIVES)
    assert tuple(_action(parser, "render", "--primitive").choices) == vocabulary.PRIMITIVES
    for primitive in vocabulary.PRIMITIVES:
        body = '[[passes]]\nvertex = "v.vert"\nmesh = "none"\nvertex_count = 6\n'
        body += f'fragment = "f.frag"\nprimitive = "{primitive}"\n'
        project = load_project(_project(tmp_path, primitive, body, ("v.vert", "f.frag")))
        assert project.passes[0].primitive == primitive
        args = parser.parse_args(["render", "-f", "f.frag", "--primitive", primitive.upper()])
        assert args.primitive == primitive
    assert set(vocabulary.ADJACENCY_PRIMITIVES) == {
        p for p in vocabulary.PRIMITIVES if "adjacency" in p
    }


def test_cull_blend_and_stage_choices_are_the_vocabulary(tmp_path: Path) -> None:
    parser = build_parser()
    assert tuple(_action(parser, "render", "--cull").choices) == vocabulary.CULL_MODES
    assert tuple(_action(parser, "render", "--blend").choices) == vocabulary.BLEND_MODES
    assert tuple(_action(parser, "convert-legacy", "--stage").choices) == vocabulary.STAGES
    assert _schema_enum("CullMode") == list(vocabulary.CULL_MODES)
    assert _schema_enum("BlendMode") == list(vocabulary.BLEND_MODES)
    for cull in vocabulary.CULL_MODES:
        for blend in vocabulary.BLEND_MODES:
            body = f'[[passes]]\nfragment = "f.frag"\ncull = "{cull}"\nblend = "{blend}"\n'
            (only,) = load_project(_project(tmp_path, f"{cull}-{blend}", body, ("f.frag",))).passes
            assert (only.cull, only.blend) == (cull, blend)


def test_colour_formats_textures_and_limits_agree(tmp_path: Path) -> None:
    assert _schema_enum("ColorFormatName") == list(vocabulary.COLOR_FORMATS)
    assert _schema_enum("TextureFilter") == list(vocabulary.TEXTURE_FILTERS)
    assert _schema_enum("TextureWrap") == list(vocabulary.TEXTURE_WRAPS)
    assert _schema_enum("TextureKind") == list(vocabulary.TEXTURE_KINDS)
    folder = _project(tmp_path, "formats", "", ("f.frag",))
    # at most MAX_COLOR_ATTACHMENTS per target: split the formats over targets
    lines, passes = [], []
    for i, fmt in enumerate(vocabulary.COLOR_FORMATS):
        lines.append(f'[targets.t{i}]\ncolors = {{ c = "{fmt}" }}\n')
        passes.append(f'[[passes]]\nfragment = "f.frag"\ntarget = "t{i}"\n')
    (folder / PROJECT_FILE).write_text("".join(lines + passes))
    project = load_project(folder)
    for i, (fmt, record) in enumerate(vocabulary.COLOR_FORMATS.items()):
        attachment = project.targets[f"t{i}"].colors[0]
        assert attachment.format == fmt
        assert (attachment.components, attachment.dtype) == record
    size = json_schema()["$defs"]["ProjectInfo"]["properties"]["size"]
    assert size["items"]["maximum"] == vocabulary.MAX_SIZE
    with pytest.raises(InputError, match=str(vocabulary.MAX_SIZE)):
        build_parser().parse_args(["render", "--size", f"{vocabulary.MAX_SIZE + 1}x1"])
    build_parser().parse_args(["render", "--size", f"{vocabulary.MAX_SIZE}x1"])


def test_stage_macros_are_reserved_in_defines(tmp_path: Path) -> None:
    for stage, macro in vocabulary.STAGE_MACROS.items():
        assert vocabulary.Stage(stage).macro == macro
        body = f'[defines]\n{macro} = 1\n[[passes]]\nfragment = "f.frag"\n'
        with pytest.raises(ProjectError, match=f"'{macro}' is reserved"):
            load_project(_project(tmp_path, stage, body, ("f.frag",)))


def test_names_module_re_exports_the_vocabulary() -> None:
    for name in ("BUILTIN_MESHES", "MESH_FORMATS", "PRIMITIVES", "PRIMITIVE_CLASS"):
        assert getattr(names, name) is getattr(vocabulary, name)
    assert dict(names.PRIMITIVE_INPUTS) == {
        p.name: (p.gs_vertices, p.gs_input) for p in vocabulary.PRIMITIVE_TABLE
    }


def test_type_names_match_the_enums() -> None:
    assert get_args(vocabulary.CullModeName) == vocabulary.CULL_MODES
    assert get_args(vocabulary.BlendModeName) == vocabulary.BLEND_MODES
    assert get_args(vocabulary.StageName) == vocabulary.STAGES
    assert get_args(vocabulary.TextureKindName) == vocabulary.TEXTURE_KINDS
    assert get_args(vocabulary.TextureFilterName) == vocabulary.TEXTURE_FILTERS
    assert get_args(vocabulary.TextureWrapName) == vocabulary.TEXTURE_WRAPS
    assert tuple(s.value for s in vocabulary.Stage) == vocabulary.STAGES
    assert tuple(p.value for p in vocabulary.Primitive) == vocabulary.PRIMITIVES
    assert tuple(g.value for g in vocabulary.GeometryInput) == vocabulary.GEOMETRY_INPUTS
    assert tuple(g.value for g in vocabulary.GeometryOutput) == vocabulary.GEOMETRY_OUTPUTS
    assert set(vocabulary.GEOMETRY_INPUTS) == set(vocabulary.PRIMITIVE_CLASS.values())


def test_gl_modes_are_moderngls() -> None:
    moderngl = pytest.importorskip("moderngl")
    for primitive, mode in vocabulary.GL_MODES.items():
        assert getattr(moderngl, primitive.upper()) == mode
    assert vocabulary.PRIMITIVE_BY_GL_MODE[moderngl.TRIANGLES_ADJACENCY] == "triangles_adjacency"


def test_toml_parse_helper_still_reports_positions(tmp_path: Path) -> None:
    with pytest.raises(ProjectError, match=r"x\.toml:1:\d+: TOML syntax error"):
        parse_toml("a = [1,", tmp_path / "x.toml")
