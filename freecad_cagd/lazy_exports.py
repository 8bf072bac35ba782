"""PEP 562 lazy re-export of names from the modules that hold them."""
import importlib


def lazy_exports(package_name, exports, package_globals):
    """``(__getattr__, __dir__)`` for a package exporting ``exports`` = {name: module path}."""

    def __getattr__(name):
        if name not in exports:
            raise AttributeError("module %r has no attribute %r" % (package_name, name))
        return getattr(importlib.import_module(exports[name]), name)

    def __dir__():
        return sorted(list(package_globals) + list(exports))

    return __getattr__, __dir__
