"""UI translations through bpy.app.translations (English is the source language)."""


def translations():
    from .ja_jp import JA_JP
    return {"ja_JP": {("*", en): ja for en, ja in JA_JP.items()} |
            {("Operator", en): ja for en, ja in JA_JP.items()}}
