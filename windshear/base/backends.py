"""The names of the ways a compiled loop can run, shared by the engine and the command line
(which checks them before importing CasADi)."""

__all__ = ["BACKENDS"]

BACKENDS = ("auto", "c", "vm")
"""``"c"``: generated C compiled to a shared library; ``"vm"``: CasADi's virtual machine;
``"auto"``: C when a compiler exists, else the VM (:func:`windshear.montecarlo.codegen.compiled_or_vm`)."""
