"""The shared consoles of the CLI print text as it is (no markup, no emoji codes)."""

from featherstar.cli import common


def test_the_consoles_print_text_as_it_is():
    """A record id like ``urn:x:1`` or a path with ``:smile:`` must not become an emoji."""
    for con in (common.console, common.err_console):
        with con.capture() as captured:
            con.print("urn:x:1 :smile: [b]x[/b]")
        assert captured.get().strip() == "urn:x:1 :smile: [b]x[/b]"
