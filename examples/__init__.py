"""The code the tutorials (``docs/tutorials/``) show, run by ``tests/recipes/test_tutorials.py``.

``examples/conf`` holds their config options; ``hydra.searchpath=[file://examples/conf]``
adds it to ``conf/``, so ``python run.py`` finds ``agent=keyword`` or ``eval=test_mini``.
"""
