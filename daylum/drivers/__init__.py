"""The drivers of the path tracer: sensor grids, pictures, the annual study's runs."""
