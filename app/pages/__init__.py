"""The dashboard pages, one module each (registered with ``dash.register_page``)."""
