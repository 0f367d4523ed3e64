"""The commands of ``sbw4ws-sim`` (dispatched by :mod:`sbw4ws_sim.__main__`), one module
each: :mod:`.run` (the main command: the whole car through a manoeuvre; ``sbw4ws-sim`` or
``sbw4ws-sim run``), :mod:`.sweep`, :mod:`.linearize`, :mod:`.sensitivities`; the main
command's output folder (:mod:`.outputs`); and :mod:`.common`, what the commands share (exit
statuses, the one-line error, argparse helpers, the quiet end in a closed pipe).
"""
