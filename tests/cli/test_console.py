"""The shared consoles of the CLI print text as it is (no markup, no emoji codes)."""


def test_the_consoles_print_text_as_it_is():
    """A record id like ``urn:x:1`` or a path with ``:smile:`` must not become an emoji."""
    import io

    from featherstar.cli import common

    for con in (common.console, common.err_console):
        buf = io.StringIO()
        saved = con.file
        con.file = buf
        try:
            con.print("urn:x:1 :smile: [b]x[/b]")
        finally:
            con.file = saved
        assert buf.getvalue().strip() == "urn:x:1 :smile: [b]x[/b]"
