"""Model layer: the quarter car, the linear delay equation, road inputs, parameter axes.

Nothing here depends on another layer of delaysusp.
"""
