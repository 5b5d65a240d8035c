"""``lightmodel explore`` with a hostile environment: trame's own variables must not make it write or delete.

``TRAME_LOG_NETWORK=PATH`` makes trame delete ``PATH`` when the server starts
and append every state change to it (following links): a file write and
delete chosen by the environment, not by the user's command line.
"""

from __future__ import annotations

VICTIM_TEXT = "notes the user keeps\n"


def test_trame_log_network_writes_and_deletes_nothing(module_explorers, wslink, tmp_path):
    talk, _, _ = wslink
    victim = tmp_path / "notes.txt"
    victim.write_text(VICTIM_TEXT)
    link = tmp_path / "log-link"
    link.symlink_to(victim)
    for path in (victim, link):
        e = module_explorers(env={"TRAME_LOG_NETWORK": str(path)})

        async def drive(c, secret=e.secret):
            await c.hello(secret)
            await c.update(kd=0.25)
            await c.wait_pushed("readout_lm")
            return await c.state()

        assert talk(e, drive)["kd"] == 0.25
        assert victim.read_text() == VICTIM_TEXT, path
        assert link.is_symlink()
