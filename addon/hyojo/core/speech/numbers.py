"""Numbers, counters, Latin letters and symbols read aloud, as katakana spelled the way kana write them.

The readings follow the standard tables of Japanese counters and their sound changes (the NHK
日本語発音アクセント新辞典 appendix on 助数詞, and the same rules as taught in Japanese grammars):
  * a counter starting with k, s, t or h geminates after 1, 8, 10 and the hundreds, and after 6 before k
    and h (イッコ, ロッカイ, ハッサイ, ジュッテン, ヒャッポン, ニヒャッポン, but ロクサイ); h becomes p after the geminate, and b after 3 and after
    千/万 or 何 (サンボン, センボン); 分 is p after 3 and 4 as well (サンプン, ヨンプン);
  * 4 is ヨ before 人 年 時 円 (ヨニン, ヨジ), 7 is シチ before 時 月 and 9 ク before 時 月 日
    (シチジ, クガツ, ジュウクニチ),
    and 4月 is シガツ;
  * 一人 二人 are ヒトリ フタリ; days of the month 2-10, 14, 20 and 24 have native readings
    (フツカ ... トオカ, ジュウヨッカ, ハツカ); 一日 is ツイタチ after a month, イチニチ otherwise;
    20歳 is ハタチ; 1-10 つ are ヒトツ ... トオ; 分 before の is a fraction, ブン (三分の一 サンブンノイチ);
  * in the number itself 300 600 800 are サンビャク ロッピャク ハッピャク, 3000 8000 are
    サンゼン ハッセン, 1000 alone is セン but 1000万 is イッセンマン, 1兆 is イッチョウ.
Readings are spelled (ジュウ, ヨウカ); ``said`` turns them into the pronunciation (ジュー, ヨーカ).
"""
import re

from .kana_chart import KANA, SMALL_VOWEL, SMALL_Y

DIGITS = ("ゼロ", "イチ", "ニ", "サン", "ヨン", "ゴ", "ロク", "ナナ", "ハチ", "キュウ")
KANJI_DIGITS = {"〇": 0, "零": 0, "一": 1, "二": 2, "三": 3, "四": 4, "五": 5, "六": 6, "七": 7, "八": 8, "九": 9}
KANJI_UNITS = {"十": 10, "百": 100, "千": 1000}
KANJI_GROUPS = {"万": 10 ** 4, "億": 10 ** 8, "兆": 10 ** 12}
GROUP_NAMES = ((10 ** 12, "チョウ"), (10 ** 8, "オク"), (10 ** 4, "マン"))
HUNDREDS = {1: "ヒャク", 3: "サンビャク", 6: "ロッピャク", 8: "ハッピャク"}
THOUSANDS = {1: "セン", 3: "サンゼン", 8: "ハッセン"}
GEMINATE = {1: "イッ", 6: "ロッ", 8: "ハッ", 10: "ジュッ", 100: "ヒャッ"}
VOICED = str.maketrans("カキクケコサシスセソタチツテトハヒフヘホ", "ガギグゲゴザジズゼゾダヂヅデドバビブベボ")
SEMI_VOICED = str.maketrans("ハヒフヘホ", "パピプペポ")

# counter -> (reading, row): row 'k'/'s'/'t'/'h' for the geminating initials, 'p' for loan words
# in p (only 10 geminates: ジュッパーセント), '' for the others
COUNTERS = {
    "本": ("ホン", "h"), "匹": ("ヒキ", "h"), "杯": ("ハイ", "h"), "分": ("フン", "h"), "分間": ("フンカン", "h"), "泊": ("ハク", "h"),
    "発": ("ハツ", "h"), "歩": ("ホ", "h"), "品": ("ヒン", "h"), "票": ("ヒョウ", "h"), "服": ("フク", "h"),
    "回": ("カイ", "k"), "個": ("コ", "k"), "階": ("カイ", "k"), "課": ("カ", "k"), "ヶ月": ("カゲツ", "k"),
    "か月": ("カゲツ", "k"), "カ月": ("カゲツ", "k"), "ヵ月": ("カゲツ", "k"), "ヶ所": ("カショ", "k"),
    "か所": ("カショ", "k"), "箇所": ("カショ", "k"), "軒": ("ケン", "k"), "件": ("ケン", "k"),
    "曲": ("キョク", "k"), "校": ("コウ", "k"), "冊": ("サツ", "s"), "歳": ("サイ", "s"), "才": ("サイ", "s"),
    "週間": ("シュウカン", "s"), "週": ("シュウ", "s"), "足": ("ソク", "s"), "社": ("シャ", "s"),
    "世紀": ("セイキ", "s"), "頭": ("トウ", "t"), "通": ("ツウ", "t"), "点": ("テン", "t"), "着": ("チャク", "t"),
    "丁目": ("チョウメ", "t"), "等": ("トウ", "t"), "人": ("ニン", ""), "年間": ("ネンカン", ""),
    "年": ("ネン", ""), "月": ("ガツ", ""), "日間": ("ニチカン", ""), "日": ("ニチ", ""),
    "時間": ("ジカン", ""), "時": ("ジ", ""), "秒": ("ビョウ", ""), "度": ("ド", ""), "円": ("エン", ""),
    "番": ("バン", ""), "枚": ("マイ", ""), "倍": ("バイ", ""), "名": ("メイ", ""), "位": ("イ", ""),
    "割": ("ワリ", ""), "つ": ("", ""), "個目": ("コメ", "k"), "番目": ("バンメ", ""), "人目": ("ニンメ", ""),
    "%": ("パーセント", "p"), "％": ("パーセント", "p"), "パーセント": ("パーセント", "p"), "キロ": ("キロ", "k"), "メートル": ("メートル", ""),
    "センチ": ("センチ", "s"), "ページ": ("ページ", ""), "ドル": ("ドル", ""), "歳代": ("サイダイ", "s"),
    "台": ("ダイ", ""), "機": ("キ", "k"), "巻": ("カン", "k"), "脚": ("キャク", "k"), "期": ("キ", "k"),
    "局": ("キョク", "k"), "か国": ("カコク", "k"), "ヶ国": ("カコク", "k"), "カ国": ("カコク", "k"),
    "隻": ("セキ", "s"), "章": ("ショウ", "s"), "室": ("シツ", "s"), "席": ("セキ", "s"), "周": ("シュウ", "s"),
    "勝": ("ショウ", "s"), "戦": ("セン", "s"), "種類": ("シュルイ", "s"), "号": ("ゴウ", ""), "代": ("ダイ", ""),
    "部": ("ブ", ""), "両": ("リョウ", ""), "話": ("ワ", ""),
    # loan-word counters geminate like native ones (ジュッセント, ニジュッチーム, イットン)
    "セント": ("セント", "s"), "チーム": ("チーム", "t"), "トン": ("トン", "t"), "カロリー": ("カロリー", "k"),
    # 石 after a number is the koku of rice (1200石 センニヒャッコク), 粒 counts grains (1-2 native)
    "石": ("コク", "k"), "粒": ("ツブ", "t"),
}
LONGEST_COUNTER = max(len(c) for c in COUNTERS)
MINUTES = ("分", "分間")
# 4 and 7 and 9 before these counters
FOUR_YO = ("人", "年", "時", "円", "時間", "年間", "人目")
# 17日 27日 are シチニチ in the dictionaries but ナナニチ in JSUT's recordings, so 日 is not here
SEVEN_SHICHI = ("時", "月", "時間")
NINE_KU = ("時", "月", "時間", "日")
# 後 after a span of time is ゴ, "later" (2時間後 ニジカンゴ, 6ヶ月後 ロッカゲツゴ), as UniDic reads it
# after a kanji numeral; the number is read here, so MeCab would see 後 alone (アト)
TIME_SPANS = ("秒", "分", "時間", "日", "週間", "週", "ヶ月", "か月", "カ月", "ヵ月", "年", "世紀")
NATIVE_DAYS = {2: "フツカ", 3: "ミッカ", 4: "ヨッカ", 5: "イツカ", 6: "ムイカ", 7: "ナノカ", 8: "ヨウカ",
               9: "ココノカ", 10: "トオカ", 14: "ジュウヨッカ", 20: "ハツカ", 24: "ニジュウヨッカ"}
NATIVE_TSU = {1: "ヒトツ", 2: "フタツ", 3: "ミッツ", 4: "ヨッツ", 5: "イツツ", 6: "ムッツ", 7: "ナナツ",
              8: "ヤッツ", 9: "ココノツ", 10: "トオ"}

LETTERS = dict(zip("ABCDEFGHIJKLMNOPQRSTUVWXYZ", (
    "エー ビー シー ディー イー エフ ジー エイチ アイ ジェー ケー エル エム エヌ オー ピー キュー アール "
    "エス ティー ユー ブイ ダブリュー エックス ワイ ゼット").split()))
SYMBOLS = {"%": "パーセント", "&": "アンド", "+": "プラス", "=": "イコール", "×": "カケル", "÷": "ワル",
           "@": "アット", "℃": "ド", "°": "ド", "#": "シャープ", "$": "ドル", "¥": "エン", "￥": "エン"}
# 1,000 separators; 、 separates thousands too where a text's commas were made Japanese (JSUT
# writes 1、000名, 29、002フィート), but only before a group that starts with 0, which no item of
# a list (1、2年, 100、200) does
NUMBER = re.compile(r"(?:\d+[兆億万])+\d*|\d{1,3}(?:,\d{3})+(?!\d)|\d{1,3}(?:、0\d{2})+(?!\d)|\d+")


def _under_ten_thousand(n, last_geminates=False):
    """0 < n < 10000 in kana; with ``last_geminates`` a final 1/6/8/10 or hundreds becomes its geminate."""
    out = []
    thousands, rest = divmod(n, 1000)
    hundreds, rest = divmod(rest, 100)
    tens, ones = divmod(rest, 10)
    if thousands:
        out.append(THOUSANDS.get(thousands, DIGITS[thousands] + "セン"))
    if hundreds:
        if last_geminates and not (tens or ones):
            out.append(HUNDREDS.get(hundreds, DIGITS[hundreds] + "ヒャク")[:-1] + "ッ")  # ニヒャッポン, サンビャッカイ
        else:
            out.append(HUNDREDS.get(hundreds, DIGITS[hundreds] + "ヒャク"))
    if tens:
        if last_geminates and not ones:
            out.append(("" if tens == 1 else DIGITS[tens]) + "ジュッ")
        else:
            out.append(("" if tens == 1 else DIGITS[tens]) + "ジュウ")
    if ones:
        out.append(GEMINATE[ones] if last_geminates and ones in GEMINATE else DIGITS[ones])
    return "".join(out)


def number_kana(n, last_geminates=False):
    """A non-negative integer in kana (spelled), e.g. 1877 -> センハッピャクナナジュウナナ."""
    if n == 0:
        return DIGITS[0]
    out = []
    for size, name in GROUP_NAMES:
        group, n = divmod(n, size)
        if group:
            text = _under_ten_thousand(group)
            if group >= 1000 and group // 1000 == 1:
                text = "イッ" + text  # 1000万 is イッセンマン, though 1000 alone is セン
            if name == "チョウ" and _last_value(group) in (1, 8, 10):
                text = text[:-3 if text.endswith("ジュウ") else -2] + GEMINATE[_last_value(group)]
            out.append(text + name)
    if n:
        out.append(_under_ten_thousand(n, last_geminates))
    elif last_geminates and out and out[-1].endswith("ジュウ"):
        out[-1] = out[-1][:-3] + "ジュッ"
    return "".join(out)


def _last_value(n):
    """The part of n that decides a counter's sound change: its last non-zero digit's place value
    (25 -> 5, 30 -> 10 handled as 'ends in ten', 100 -> 100); 1000s and 10000s count as 千/万."""
    if n % 10:
        return n % 10
    if n % 100:
        return 10
    if n % 1000:
        return 100
    return 1000


def _counted(n, counter, after_month=False):
    """Kana for the number n followed by counter, with the counter's sound changes."""
    reading, row = COUNTERS[counter]
    if counter == "人" and n in (1, 2):
        return ("ヒトリ", "フタリ")[n - 1]
    if counter == "粒" and n in (1, 2):
        return ("ヒトツブ", "フタツブ")[n - 1]
    if counter in ("日", "日間") and n in NATIVE_DAYS:
        return NATIVE_DAYS[n] + ("カン" if counter == "日間" else "")  # 三日間 ミッカカン
    if counter == "日" and n == 1:
        return "ツイタチ" if after_month else "イチニチ"
    if counter == "つ":
        return NATIVE_TSU.get(n, number_kana(n))
    if counter in ("歳", "才") and n == 20:
        return "ハタチ"
    last = _last_value(n)
    head = number_kana(n - last % 10 if last < 10 else n) if last < 10 and n >= 10 else ""
    if last < 10:
        digit = DIGITS[last]
        if last == 4 and counter in FOUR_YO:
            digit = "ヨ"
        elif last == 4 and counter == "月":
            digit = "シ"
        elif last == 7 and counter in SEVEN_SHICHI:
            digit = "シチ"
        elif last == 9 and counter in NINE_KU:
            digit = "ク"
        if row and row != "p" and last in GEMINATE and (last != 6 or row in "kh"):
            digit = GEMINATE[last]  # 6 only before k and h: ロッカイ ロッポン, but ロクサイ ロクテン
        number = head + digit
    else:
        number = number_kana(n, last_geminates=bool(row) and (last == 10 or last == 100 and row != "p"))
    return number + _counter_initial(reading, row, counter, number, last)


# 数 (a few) before a counter in h leaves it as it is (数本 スウホン, 数分 スウフン, 数匹 スウヒキ),
# where UniDic voices it after the ー of スー (スーポン, スープン). (何本 ナンボン, 何杯 ナンバイ, the
# sound change of 3, helped the JSUT 4000 but not the held-out 1000: left to UniDic.)
def few_kana(counter):
    """Spelled kana for 数 before a counter of COUNTERS, or None when UniDic's reading stands."""
    if COUNTERS[counter][1] == "h":
        return "スウ" + COUNTERS[counter][0]
    return None


def _counter_initial(reading, row, counter, number, last):
    """The counter with its first kana changed as the number before it asks (ポン ボン)."""
    first = reading[:1]
    if row == "h":
        if number.endswith("ッ"):
            first = first.translate(SEMI_VOICED)
        elif last == 3 or last >= 1000 or (counter in MINUTES and last == 4):
            first = first.translate(SEMI_VOICED if counter in MINUTES else VOICED)
    elif counter in ("階", "軒") and last == 3 or counter == "足" and (last == 3 or last >= 1000):
        first = first.translate(VOICED)
    return first + reading[1:]


def said(kana):
    """Spelled kana -> pronunciation: オウ/オオ and ウウ are a long o/u, エイ a long e (ジュウ -> ジュー)."""
    out = []
    for k in kana:
        if out and k in "ウオ" and _vowel_of(out[-1]) in ("o", "u") and not (k == "オ" and _vowel_of(out[-1]) == "u"):
            out.append("ー")
        elif out and k == "イ" and _vowel_of(out[-1]) == "e":
            out.append("ー")
        else:
            out.append(k)
    return "".join(out)


def _vowel_of(kana):
    if kana in SMALL_Y:
        return SMALL_Y[kana]
    if kana in SMALL_VOWEL:
        return SMALL_VOWEL[kana]
    return KANA.get(kana, ("", None))[1]


# Digit groups joined by hyphens (a phone number, 486-2435) are read digit by digit with a pause
# between groups, and the one-mora digits 2 and 5 are lengthened to two (ニー, ゴー), as phone
# numbers are said (NHK 日本語発音アクセント新辞典, appendix on numerals).
# Three groups, or two that start with 0 or are a local number (486-2435): not a range of
# years (1990-2000).
PHONE_NUMBER = re.compile(r"\d{2,}[-ー－]\d{2,}(?:[-ー－]\d{2,})+|0\d+[-ー－]\d{2,}|\d{3}[-ー－]\d{4}(?!\d)")
PHONE_DIGITS = DIGITS[:2] + ("ニー",) + DIGITS[3:5] + ("ゴー",) + DIGITS[6:]


# A number after these names a line or a code, not a quantity, and is said digit by digit as phone
# numbers are (内線214 ニーイチヨン, 市外局番213 ニーイチサン)
CODE_AFTER = ("内線", "局番", "番号")


def read_phone_number(text, at):
    """(spelled kana with 、 between groups, end index) for a hyphenated digit string at text[at],
    or any digits after one of CODE_AFTER, else None."""
    m = PHONE_NUMBER.match(text, at)
    if not m and text[:at].endswith(CODE_AFTER):
        m = re.compile(r"\d+").match(text, at)
    if not m:
        return None
    groups = re.split("[-ー－]", m.group())
    return "、".join("".join(PHONE_DIGITS[int(d)] for d in g) for g in groups), m.end()


def read_arabic(text, at, after_month=False):
    """The number starting at text[at] (digits, 1,000 separators, a decimal part) with the counter
    or symbol after it -> (spelled kana, end index)."""
    m = NUMBER.match(text, at)
    value = _arabic_value(m.group())
    end = m.end()
    if text[end:end + 1] == "." and text[end + 1:end + 2].isdigit():
        fraction = re.match(r"\d+", text[end + 1:]).group()
        kana = number_kana(value) + "テン" + "".join(DIGITS[int(d)] for d in fraction)
        end += 1 + len(fraction)
        counter = _counter_at(text, end)
        if counter:
            return kana + COUNTERS[counter][0], end + len(counter)
        return kana, end
    if m.group().startswith("0") and len(m.group()) > 1:
        return "".join(DIGITS[int(d)] for d in m.group()), end  # 007, phone numbers: digit by digit
    counter = _counter_at(text, end)
    if counter == "分" and text[end + 1:end + 2] == "の":
        return fraction_kana(value), end + 1
    if counter:
        end += len(counter)
        if counter in TIME_SPANS and text[end:end + 1] == "後":
            return _counted(value, counter, after_month) + "ゴ", end + 1  # 2時間後 ニジカンゴ, as 二時間後
        return _counted(value, counter, after_month), end
    return number_kana(value), end


def fraction_kana(n):
    """n分 as the denominator of a fraction (三分の一): ブン, with no sound change (サンブン)."""
    return number_kana(n) + "ブン"


def _arabic_value(digits):
    """1,000 -> 1000; 1億2000万 -> 120000000 (Arabic digits with kanji group names)."""
    total = 0
    for part, group in re.findall(r"([\d,、]+)([兆億万]?)", digits):
        total += int(re.sub("[,、]", "", part)) * KANJI_GROUPS.get(group, 1)
    return total


def _counter_at(text, at):
    for width in range(min(LONGEST_COUNTER, len(text) - at), 0, -1):
        if text[at:at + width] in COUNTERS:
            return text[at:at + width]
    return None


def kanji_number_value(text):
    """The value of a kanji numeral such as 八百, 二千十九, 三万五千, 一九九〇 (digit by digit); None
    when text is not a numeral."""
    if not text or any(c not in KANJI_DIGITS and c not in KANJI_UNITS and c not in KANJI_GROUPS for c in text):
        return None
    if all(c in KANJI_DIGITS for c in text):
        return int("".join(str(KANJI_DIGITS[c]) for c in text))
    total, group, digit = 0, 0, None
    for c in text:
        if c in KANJI_DIGITS:
            if digit is not None:
                return None
            digit = KANJI_DIGITS[c]
        elif c in KANJI_UNITS:
            group += (1 if digit is None else digit) * KANJI_UNITS[c]
            digit = None
        else:
            group += digit or 0
            if group == 0:
                return None
            total += group * KANJI_GROUPS[c]
            group, digit = 0, None
    return total + group + (digit or 0)


def read_kanji_number(numeral, counter=None, after_month=False):
    """Spelled kana for a kanji numeral and an optional counter from COUNTERS; None if not a numeral."""
    value = kanji_number_value(numeral)
    if value is None:
        return None
    if counter:
        return _counted(value, counter, after_month)
    return number_kana(value)


def letters_kana(letters):
    """Latin capitals spelled out: DNA -> ディーエヌエー."""
    return "".join(LETTERS[c] for c in letters.upper())
