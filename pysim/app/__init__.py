"""The application layer: the command line, ``make run``'s report, ``make bench``.  Nothing in the
package imports it."""

__all__: list[str] = []
