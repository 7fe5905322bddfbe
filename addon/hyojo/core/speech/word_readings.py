"""MeCab's words corrected to be read as said: numerals joined with their counters (八 百 ハッピャク,
一 本 イッポン), words whose numerals count nothing (三日月), the sound changes UniDic leaves out
between words (一酸化 イッサンカ, rendaku in 貯金箱 チョキンバコ, 川 カワ at a phrase's start), and
readings that depend on the words around (何も ナニモ, 後に ノチニ, 世界中 セカイジュウ).

Each correction was kept because it fixed more JSUT sentences than it broke (docs/speech.md).
``correct`` changes the words in place; kana.py reads them after.
"""
import re

from . import dictionary as dictionaries
from . import numbers
from .kana_chart import is_kanji


def correct(words, ends_phrase=False):
    """All the corrections after numerals are joined, in order, on one run's words; ``ends_phrase``
    says the run is followed by punctuation or the end of the text."""
    _full_numerals(words)
    _geminate_one(words)
    _unvoice_word_starts(words)
    _voice_compound_heads(words)
    _context_readings(words, ends_phrase)


def merge_numerals(words, dic):
    """Numerals the dictionary cut into digits (八 百) or that carry a counter (一 本, 八 日) -> one
    word read by numbers.py, with the sound changes dictionaries miss (ハッピャク, イッポン, ヨウカ)."""
    out, k = [], 0
    while k < len(words):
        lexical = _lexical_numeral_word(words, k)
        if lexical:
            out.append(lexical[0])
            k = lexical[1]
            continue
        few = _few(words, k)
        if few:
            out.append(few)
            k += 2
            continue
        j = k
        while j < len(words) and words[j].pos.startswith(dic.numeral if dic else "名詞,数") \
                and numbers.kanji_number_value(words[j].surface) is not None:
            j += 1
        if j == k:
            out.append(words[k])
            k += 1
            continue
        numeral = "".join(w.surface for w in words[k:j])
        counter = _counter_after(words, j, numeral)
        after_month = bool(out) and out[-1].surface.endswith("月")
        if j - k == 1 and counter is None:
            out.append(words[k])
            k += 1
            continue
        if counter == "分" and j + 1 < len(words) and words[j + 1].surface == "の" \
                and numbers.kanji_number_value(numeral) is not None:
            kana = numbers.fraction_kana(numbers.kanji_number_value(numeral))
        else:
            kana = numbers.read_kanji_number(numeral, counter, after_month)
        end = j + (1 if counter else 0)
        if kana is None:
            out.extend(words[k:end])
        else:
            out.append(dictionaries.Word(numeral + (counter or ""), kana, numbers.said(kana), "名詞,数"))
        k = end
    return out


def _few(words, k):
    """数 and the counter after it (数本 スウホン) as one Word, else None."""
    if k + 1 >= len(words) or words[k].surface != "数" or words[k + 1].surface not in numbers.COUNTERS:
        return None
    kana = numbers.few_kana(words[k + 1].surface)
    if kana is None:
        return None
    return dictionaries.Word(words[k].surface + words[k + 1].surface, kana, numbers.said(kana), "名詞,数")


# Words whose numerals count nothing, read as any dictionary gives them (大辞林), where UniDic cuts
# them into numeral and counter (三 日 月 ミッカガツ) or reads them as one rarer word
LEXICAL_NUMERAL_WORDS = {"三日月": "ミカヅキ", "二人三脚": "ニニンサンキャク", "一石二鳥": "イッセキニチョウ",
                         "一期一会": "イチゴイチエ", "一昨日": "オトトイ", "一昨年": "オトトシ",
                         "三つ子": "ミツゴ", "四つ子": "ヨツゴ", "五つ子": "イツツゴ", "一晩": "ヒトバン",
                         "一財産": "ヒトザイサン", "五分五分": "ゴブゴブ", "四六時中": "シロクジチュウ",
                         "第一人者": "ダイイチニンシャ", "三つ葉": "ミツバ", "四つ葉": "ヨツバ",
                         "一か八か": "イチカバチカ"}
LONGEST_LEXICAL = max(len(w) for w in LEXICAL_NUMERAL_WORDS)
# a date in kanji that UniDic takes for a surname (四月一日 ワタヌキ, 八月一日 ホズミ)
KANJI_DATE = re.compile("([〇一二三四五六七八九十]+)月([〇一二三四五六七八九十]+)日")


def _lexical_numeral_word(words, k):
    """(one Word, index after it) when words[k:] start with a lexical numeral word or words[k] is a
    kanji date, else None."""
    date = KANJI_DATE.fullmatch(words[k].surface)
    if date:
        kana = (numbers.read_kanji_number(date.group(1), "月")
                + numbers.read_kanji_number(date.group(2), "日", after_month=True))
        return dictionaries.Word(words[k].surface, kana, numbers.said(kana), "名詞,数"), k + 1
    surface = ""
    for j in range(k, min(len(words), k + LONGEST_LEXICAL)):
        surface += words[j].surface
        if surface in LEXICAL_NUMERAL_WORDS:
            kana = LEXICAL_NUMERAL_WORDS[surface]
            return dictionaries.Word(surface, kana, numbers.said(kana), "名詞,数"), j + 1
        if len(surface) >= LONGEST_LEXICAL:
            break
    return None


# 十分 before these is the adjective "enough" (ジュウブン), not ten minutes
ENOUGH_BEFORE = ("に", "な", "だ", "で", "です", "では", "だっ")
# a numeral read before these keeps its full form (一次 イチジ, not UniDic's イッジ): only
# k s t h p geminate
GEMINATING = "カキクケコサシスセソタチツテトハヒフヘホパピプペポ"
FULL_FORM = {"イッ": "イチ", "ロッ": "ロク", "ハッ": "ハチ", "ジュッ": "ジュウ", "ヒャッ": "ヒャク"}


def _counter_after(words, j, numeral):
    """The counter of COUNTERS that follows a numeral at words[j], or None: not 分 in 十分に
    (enough)."""
    if j >= len(words) or words[j].surface not in numbers.COUNTERS:
        return None
    nxt = words[j + 1].surface if j + 1 < len(words) else ""
    if words[j].surface == "分" and numeral == "十" and nxt in ENOUGH_BEFORE:
        return None
    return words[j].surface


def _full_numerals(words):
    """UniDic's geminate numeral forms (イッ) before a word that does not start with k s t h p;
    its older geminate of 十, ジッ, is said ジュッ as numbers.py says it (五十銭 ゴジュッセン)."""
    for w in words:
        if w.pos.startswith("名詞,数") and "ジッ" in w.said:
            w.said, w.spelled = w.said.replace("ジッ", "ジュッ"), w.spelled.replace("ジッ", "ジュッ")
    for k, w in enumerate(words[:-1]):
        following = words[k + 1].said[:1]
        if w.pos.startswith("名詞,数") and w.said in FULL_FORM and following and following not in GEMINATING:
            w.said = w.spelled = FULL_FORM[w.said]


HANDAKUTEN = str.maketrans("ハヒフヘホ", "パピプペポ")


def _geminate_one(words):
    """一 before a kanji word that starts with k, s, t or h is イッ, and h becomes p (一酸化 イッサンカ,
    一戸建て イッコダテ, 一小節 イッショーセツ, 一歩 イッポ): the sound change the counters have
    (numbers.py), which UniDic leaves out when 一 stands alone before a noun."""
    for k, w in enumerate(words[:-1]):
        nxt = words[k + 1]
        ordinal = k > 0 and words[k - 1].surface == "第"  # 第一主題 ダイイチシュダイ: an ordinal keeps イチ
        if w.pos.startswith("名詞,数") and w.surface.endswith("一") and w.said.endswith("イチ") and not ordinal \
                and is_kanji(nxt.surface[:1]) and nxt.pos.startswith(("名詞", "接尾辞")) \
                and nxt.said[:1] in GEMINATING:
            w.said = w.spelled = w.said[:-1] + "ッ"
            nxt.said, nxt.spelled = (r[:1].translate(HANDAKUTEN) + r[1:] for r in (nxt.said, nxt.spelled))


# Words UniDic pronounces otherwise than most speakers do today: more formally (私 ワタクシ, in
# _context_readings),
# or more colloquially (本当 ホント); いう is said ユー; in speech 明日 is アシタ (アス in writing);
# 町中 is マチジュウ, all over town, more than マチナカ, downtown.
# Measured on the JSUT kana (docs/speech.md), where each was wrong more often than right.
# 出生 and 早急 are シュッセイ and ソウキュウ today, the readings the NHK dictionary and 大辞林 give
# beside the older シュッショウ and サッキュウ (JSUT: 3 of 3, 2 of 2).
SAID_AS = {"本当": "ホントー", "いう": "ユー", "言う": "ユー", "明日": "アシタ", "町中": "マチジュー",
           "出生": "シュッセー", "早急": "ソーキュー"}
# 母さん 父さん 兄さん 姉さん (お母さん): the family words before さん take their familiar forms
FAMILY_BEFORE_SAN = {"母": "カア", "父": "トウ", "兄": "ニイ", "姉": "ネエ"}
# 中 after a place or a span of time is ジュウ, throughout (世界中, 一日中); after an activity チュウ,
# during (会議中, 午前中)
THROUGHOUT = ("世界", "町", "街", "国", "家", "村", "島", "体", "部屋", "学校", "日本", "一日", "日", "一年", "年", "一晩", "晩", "夜")
# 描く is えがく (depict) but かく when what is drawn is a picture (絵を描く, グラフに描く)
DRAWN = ("絵", "図", "グラフ", "線", "円", "地図", "漫画", "マンガ", "イラスト")
# 何時 in kanji asks the hour (ナンジ: the 常用漢字表 gives no いつ for it) but for いつか いつも
# いつの間に, which are written 何時 too
ITSU_BEFORE = ("か", "も", "の", "しか", "でも")
# 何 is ナン before most words (何の, 何度) but ナニ before these particles (何も, 何か, 何が, 何を,
# 何より) and where it ends a phrase (会って何。 何、彼に).
NANI_BEFORE = ("も", "か", "が", "を", "に", "より")
# 日本 alone is ニッポン as often as ニホン in JSUT, but the compounds UniDic cuts in two are ニホン
# (日本人 ニホンジン, 日本語 ニホンゴ, 日本酒 ニホンシュ).
NIHON_BEFORE = ("人", "語", "酒", "食", "海", "茶", "髪", "画", "刀", "料理", "文化", "国内", "国外", "国有")


# 種 実 風 as the Sino-Japanese シュ ジツ フウ are bound: they follow a noun or a demonstrative (その
# 種, 各種, 実に, 実は, 日本風に). Standing free (opening the phrase, or after a clause: まいた種は, 種が
# 芽を, 実が成る, 実を結ぶ, 風に乗って) they are the native nouns タネ ミ カゼ before a particle, but for 実は and 実に
# (actually, truly) and 実を言うと (to tell the truth), which stay ジツ.
FREE_NATIVE = {"種": ("シュ", "タネ", ("が", "を", "は", "も", "に")), "実": ("ジツ", "ミ", ("が", "を", "も")),
               "風": ("フー", "カゼ", ("が", "を", "は", "も", "に", "で"))}


def _says_the_truth(words, k):
    """実を言う, 実を申せば: 実 is the truth (ジツ), not a fruit."""
    after = words[k + 2].surface if k + 2 < len(words) else ""
    return words[k].surface == "実" and after.startswith(("言", "い", "申"))


# 不 is ブ, not フ, before these (大辞林, the NHK dictionary: 不気味 ブキミ, 不器用 ブキヨウ, 不細工
# ブサイク); the second half keeps its own initial
BU_BEFORE = {"気味": "キミ", "器用": "キヨウ", "細工": "サイク", "作法": "サホウ", "用心": "ヨウジン",
             "精": "ショウ", "格好": "カッコウ", "調法": "チョウホウ", "粋": "スイ", "躾": "シツケ"}
# 御 before a Sino-Japanese word is ゴ (御自由 御家族: JSUT 10 of 12), but お before these everyday ones
# (御茶 オチャ, 御粗末 オソマツ, as the words are written お茶 お粗末)
O_BEFORE_SINO = ("茶", "粗末", "弁当", "菓子", "化粧", "天気", "世話", "風呂", "料理", "食事", "電話", "元気",
                 "正月", "得")
# 間 after a verb, an auxiliary or an adjective is アイダ, "while" (いない間, 締める間: JSUT 7 of 8;
# the eighth is 間もない, マ), but for the idiom あっという間 (マ)
CLAUSE_ENDS = ("動詞", "助動詞", "形容詞")


UNVOICED = str.maketrans("ガギグゲゴザジズゼゾダヂヅデドバビブベボパピプペポ", "カキクケコサシスセソタチツテトハヒフヘホハヒフヘホ")
# After these (or at the start of a run) no word is the second half of a compound (その川 ソノカワ)
NOT_COMPOUNDING = ("助詞", "助動詞", "補助記号", "接続詞", "感動詞", "連体詞")


def _unvoice_word_starts(words):
    """UniDic sometimes picks the voiced form a word takes inside a compound (川 ガワ, as in 小川)
    where nothing precedes it to compound with: at the start of a run or after a particle, the
    first kana is unvoiced again (川に カワニ)."""
    for k, w in enumerate(words):
        # only kanji: written kana already say whether they are voiced (タ|バコ is a mis-cut タバコ)
        if w.initial in ("濁音形", "半濁音形") and is_kanji(w.surface[0]) \
                and (k == 0 or words[k - 1].pos.startswith(NOT_COMPOUNDING)):
            # the pronunciation says ヅ and ヂ as ズ and ジ: unvoice what is spelled (作り ヅクリ ツクリ, not スクリ)
            first = w.spelled[:1] if w.spelled[:1] in ("ヅ", "ヂ") else w.said[:1]
            w.spelled, w.said = w.spelled[:1].translate(UNVOICED) + w.spelled[1:], first.translate(UNVOICED) + w.said[1:]


VOICED = str.maketrans("カキクケコサシスセソタチツテトハヒフヘホ", "ガギグゲゴザジズゼゾダヂヅデドバビブベボ")
# Rendaku is a property of native (和語) second halves, blocked by a voiced obstruent already in
# the half (Lyman's law; T. J. Vance, An Introduction to Japanese Phonology, 1987, on rendaku):
# UniDic's iType marks the native nouns that take it (濁) or mostly do (混合)
COMPOUND_VOICING = ("濁", "混合")
VOICED_OBSTRUENTS = "ガギグゲゴザジズゼゾダヂヅデドバビブベボ"
COMPOUND_HEADS = ("名詞,普通名詞", "名詞,固有名詞", "接頭辞")
# the Sino-Japanese halves that do voice after a noun (JSUT: 会社 4 of 4, 所 5 of 7, 時計 2 of 2):
# 保険会社 ホケンガイシャ, 研究所 ケンキュージョ, 腕時計 ウデドケイ (so the NHK dictionary gives
# 腕時計 置き時計 砂時計 柱時計)
SINO_JAPANESE_VOICING = ("会社", "所", "時計")
# ... but these say 所 ショ (as the NHK pronunciation dictionary gives them): 事務所 ジムショ
SHO_AFTER = ("事務", "裁判", "刑務", "事業", "営業", "製作", "奉行", "発電", "変電", "拘置", "登記")
# native nouns UniDic marks as voicing that, after a noun, are a phrase rather than a compound's half
NOT_COMPOUND_HALVES = ("近く", "勝手")


def _takes_rendaku(word):
    """Whether a word voices as the second half of a compound: a native noun UniDic marks so (its
    iType), or one of the Sino-Japanese halves that do, without a voiced obstruent already."""
    noun = (word.origin == "和" and word.pos.startswith("名詞,普通名詞")) or word.surface in SINO_JAPANESE_VOICING
    return noun and word.initial == "基本形" and word.initial_type.endswith(COMPOUND_VOICING) \
        and is_kanji(word.surface[0]) and word.surface not in NOT_COMPOUND_HALVES \
        and not any(c in VOICED_OBSTRUENTS for c in word.said[1:])


def _written_as_compound_head(surface):
    """Whether a noun can be a compound's first half written together with the next: it ends in a
    kanji (貯金|箱), is a kanji stem with its okurigana (思い|通り オモイドオリ, 出入り|口 デイリグチ), or
    a word written in hiragana or katakana (けんか|腰 ケンカゴシ, ビニール|袋 ビニールブクロ)."""
    def all_in(first, last):
        return len(surface) >= 2 and all(first <= c <= last or c == "ー" for c in surface)
    return bool(surface) and (is_kanji(surface[-1]) or (is_kanji(surface[0]) and "\u3041" <= surface[-1] <= "\u3096")
                              or all_in("\u3041", "\u3096") or all_in("\u30a1", "\u30fa"))


def _voice_compound_heads(words):
    """Rendaku (連濁): a word that is the second half of a compound written together takes the
    voiced initial its UniDic entry marks (貯金箱 チョキンバコ, 土砂降り ドシャブリ, 誕生日 タンジョービ)
    where MeCab cut the compound in two and gave each half its form alone. Sino-Japanese halves
    voice too rarely to guess (JSUT: 7 of 262 after a noun) but for 会社 and 所."""
    for k in range(1, len(words)):
        w, before = words[k], words[k - 1]
        # a Sino-Japanese half voices after a noun, not after a prefix (反時計 ハントケイ)
        heads = COMPOUND_HEADS if w.origin == "和" else COMPOUND_HEADS[:2]
        if _takes_rendaku(w) and before.pos.startswith(heads) and before.surface \
                and _written_as_compound_head(before.surface) and not (w.surface == "所" and before.surface in SHO_AFTER):
            w.spelled, w.said = (r[:1].translate(VOICED) + r[1:] for r in (w.spelled, w.said))


def _context_readings(words, ends_phrase=False):
    """Readings that depend on the next or previous word, which UniDic gets wrong: 何 before a
    particle is ナニ; 他の is ホカノ; 日本 before 人 語 酒 ... is ニホン; 日 after a weekday (日曜 日,
    cut in two by UniDic) is ビ; 後に opening a phrase is ノチニ; 山 after a name is サン; 入る in
    気に入る is イル; 間 after a verb is アイダ; 種 and 実 standing free are タネ and ミ; 通っ after
    が is トオッ (passes); 不 is ブ in 不気味 and its kind; 方 after a pronoun is ガタ."""
    for k, w in enumerate(words):
        nxt = words[k + 1].surface if k + 1 < len(words) else ""
        if w.surface == "何" and (nxt in NANI_BEFORE or (k == len(words) - 1 and ends_phrase)):
            w.said = w.spelled = "ナニ"
        elif w.surface == "他" and nxt in ("の", "に"):
            w.said = w.spelled = "ホカ"
        elif w.surface in FAMILY_BEFORE_SAN and nxt in ("さん", "様", "ちゃん"):
            w.spelled = FAMILY_BEFORE_SAN[w.surface]
            w.said = numbers.said(w.spelled)
        elif w.surface.startswith("描") and w.said.startswith("エガ") and k > 0 \
                and any(v.surface in DRAWN for v in words[max(0, k - 2):k]):
            w.said, w.spelled = "カ" + w.said[2:], "カ" + w.spelled[2:]  # 絵を描く: draw, かく
        elif w.surface == "中" and w.said == "チュー" and k > 0 and words[k - 1].surface.endswith(THROUGHOUT):
            w.said, w.spelled = "ジュー", "ジュウ"  # 世界中 throughout the world; 会議中 stays during
        elif w.surface == "何時" and nxt not in ITSU_BEFORE:
            w.said = w.spelled = "ナンジ"
        elif w.surface == "今日" and nxt == "で" and k + 2 < len(words) and words[k + 2].surface == "は":
            w.said, w.spelled = "コンニチ", "コンニチ"  # 今日では: nowadays
        elif w.surface == "御" and k + 1 < len(words) and w.said in ("ゴ", "オン") \
                and (words[k + 1].origin == "和" or nxt in O_BEFORE_SINO):
            w.said = w.spelled = "オ"
        elif w.surface == "私" and w.said == "ワタクシ" and nxt not in ("ども", "共"):
            w.said = "ワタシ"  # but 私ども stays ワタクシドモ, and 私生活 シセーカツ
        elif w.surface == "日本" and nxt in NIHON_BEFORE:
            w.said = w.spelled = "ニホン"
        elif w.surface == "日" and k > 0 and words[k - 1].surface.endswith("曜") and w.spelled == "ヒ":
            w.said = w.spelled = "ビ"
        elif w.surface == "後" and k == 0 and nxt == "に" and w.said == "アト":
            w.said = w.spelled = "ノチ"  # 後に opening a sentence or phrase is "later", のちに
        elif w.surface == "山" and k > 0 and w.said == "ヤマ" and _names_a_mountain(words[k - 1]):
            w.said = w.spelled = "サン"
        elif w.surface in FREE_NATIVE and w.said == FREE_NATIVE[w.surface][0] and nxt in FREE_NATIVE[w.surface][2] \
                and (k == 0 or words[k - 1].pos.startswith(CLAUSE_ENDS)) and not _says_the_truth(words, k):
            w.said = w.spelled = FREE_NATIVE[w.surface][1]  # まいた種は タネ, 実を結ぶ ミ; その種の シュ
        elif w.surface.startswith("通") and w.said.startswith("カヨッ") and k > 0 and words[k - 1].surface == "が":
            w.said, w.spelled = "トオッ" + w.said[3:], "トオッ" + w.spelled[3:]  # 道が通って: passes, not commutes
        elif w.surface == "不" and nxt in BU_BEFORE:
            w.said = w.spelled = "ブ"  # 不気味 ブキミ: UniDic gives フギミ, voicing the wrong half
            words[k + 1].spelled = BU_BEFORE[nxt]
            words[k + 1].said = numbers.said(BU_BEFORE[nxt])
        elif w.surface == "方" and w.said == "カタ" and k > 0 and words[k - 1].pos.startswith("代名詞"):
            w.said = w.spelled = "ガタ"  # あなた方 アナタガタ: the plural of respect after a pronoun
        elif w.surface == "間" and w.said == "マ" and k > 0 and words[k - 1].pos.startswith(CLAUSE_ENDS) \
                and nxt != "も" and words[k - 1].surface not in ("言う", "いう"):
            w.said = w.spelled = "アイダ"  # いない間: while; 間もない and あっという間 stay マ
        elif w.surface.startswith("入") and w.said.startswith("ハイ") and k > 1 \
                and (words[k - 2].surface, words[k - 1].surface) == ("気", "に"):
            w.said, w.spelled = "イ" + w.said[2:], "イ" + w.spelled[2:]  # 気に入る: キニイル, never ハイル


def _names_a_mountain(word):
    """A katakana word or a proper noun before 山 makes it a mountain's name, サン (エベレスト山, 浅間山)."""
    return word.pos.startswith("名詞,固有名詞") or (word.surface and all("\u30a1" <= c <= "\u30fa" or c == "ー"
                                                                         for c in word.surface))
