"""``reachgrasp serve`` options and ``plan --server`` with a token: one-line errors, the
token printed once or read from a file, --no-auth warns."""

from __future__ import annotations

import pytest

import reachgrasp.service.server as server_mod
from reachgrasp.cli import main


@pytest.mark.parametrize("argv, msg", [
    (["--port", "70000"], "70,000 is above the limit 65,535"),
    (["--port", "0"], "at least 1"),
    (["--queue", "-5"], "must not be negative"),
    (["--max-body", "0"], "at least 1"),
    (["--deadline", "nan"], "finite"),
])
def test_bad_serve_options_are_one_line(capsys, argv, msg):
    assert main(["serve", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert msg in err[-1] and "Traceback" not in "\n".join(err)


@pytest.fixture
def fake_serve(monkeypatch):
    got: dict = {}

    def serve(robot, **kw):
        got.update(kw, robot=robot)
    monkeypatch.setattr(server_mod, "serve", serve)
    return got


def test_a_token_is_generated_and_printed_once(capsys, fake_serve):
    assert main(["serve"]) == 0
    err = capsys.readouterr().err
    tok = fake_serve["token"]
    assert fake_serve["auth"] and len(tok) >= 32 and err.count(tok) == 1


def test_the_token_file_gives_the_token_and_it_is_not_printed(tmp_path, capsys, fake_serve):
    f = tmp_path / "token"
    f.write_text("s3cret-token-of-some-length\nignored\n")
    assert main(["serve", "--token-file", str(f), "--data-dir", str(tmp_path),
                 "--allow-builds", "--max-rank", "7"]) == 0
    assert fake_serve["token"] == "s3cret-token-of-some-length"
    assert "s3cret" not in capsys.readouterr().err
    assert fake_serve["data_dirs"] == [str(tmp_path)]
    lim = fake_serve["limits"]
    assert lim.allow_builds and lim.max_rank_grasps == 7


def test_a_short_or_missing_token_file_is_one_line(tmp_path, capsys, fake_serve):
    f = tmp_path / "token"
    f.write_text("short\n")
    assert main(["serve", "--token-file", str(f)]) == 2
    assert main(["serve", "--token-file", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "at least 16" in err[0] and "cannot read the token file" in err[1]


def test_no_auth_warns(capsys, fake_serve):
    assert main(["serve", "--no-auth"]) == 0
    assert fake_serve["auth"] is False and fake_serve["token"] is None
    assert "WARNING: --no-auth" in capsys.readouterr().err


def test_a_data_dir_that_is_no_folder_is_one_line(tmp_path):
    from reachgrasp.errors import InputError
    from reachgrasp.service.files import FileAccess

    with pytest.raises(InputError, match="not a folder"):
        FileAccess([tmp_path / "none"])


def test_plan_server_reads_the_token_file(service, data_dir, tmp_path, capsys, monkeypatch):
    client = service[0]
    monkeypatch.delenv("REACHGRASP_TOKEN", raising=False)
    monkeypatch.delenv("REACHGRASP_TOKEN_FILE", raising=False)
    out = tmp_path / "g.json"
    base = ["plan", "--server", client.url, "--scene", str(data_dir / "scene.yaml"),
            "--steps", "200", "--best", "2", "--select", "energy", "-o", str(out), "--quiet"]
    assert main(base) == 2
    assert "401" in capsys.readouterr().err
    f = tmp_path / "tok"
    f.write_text(client.token + "\n")
    assert main([*base, "--token-file", str(f)]) == 0 and out.exists()
    out.unlink()
    monkeypatch.setenv("REACHGRASP_TOKEN_FILE", str(f))
    assert main(base) == 0 and out.exists()
