"""hyojo.core.speech.numbers: numbers, counters, letters and symbols read aloud.

The table is written from the counter tables of Japanese grammars and the NHK pronunciation
dictionary's appendix (sound changes after 1 6 8 10 100, voicing after 3 and 千 万, the native
day and people counts), not from the code. Readings are spelled (ジュウ); the pronunciation
(ジュー) is checked separately.
"""
import shutil

import pytest

from hyojo.core.speech.kana import Options, read_text
from hyojo.core.speech.numbers import kanji_number_value, read_arabic, read_kanji_number, read_phone_number, said

needs_mecab = pytest.mark.skipif(shutil.which("mecab") is None, reason="needs the mecab program")

ARABIC = """
0 ゼロ|1 イチ|2 ニ|3 サン|4 ヨン|5 ゴ|6 ロク|7 ナナ|8 ハチ|9 キュウ|10 ジュウ|11 ジュウイチ|14 ジュウヨン
19 ジュウキュウ|20 ニジュウ|36 サンジュウロク|99 キュウジュウキュウ|100 ヒャク|200 ニヒャク|300 サンビャク
400 ヨンヒャク|500 ゴヒャク|600 ロッピャク|700 ナナヒャク|800 ハッピャク|900 キュウヒャク|1000 セン
2000 ニセン|3000 サンゼン|4000 ヨンセン|8000 ハッセン|9000 キュウセン|1877 センハッピャクナナジュウナナ
1999 センキュウヒャクキュウジュウキュウ|2024 ニセンニジュウヨン|10000 イチマン|20000 ニマン
100000 ジュウマン|1000000 ヒャクマン|10000000 イッセンマン|100000000 イチオク|1,000 セン
12,345 イチマンニセンサンビャクヨンジュウゴ|1万 イチマン|3億 サンオク|1兆 イッチョウ|8兆 ハッチョウ
10兆 ジュッチョウ|1億2000万 イチオクニセンマン|3.14 サンテンイチヨン|0.5 ゼロテンゴ|2.05 ニテンゼロゴ
007 ゼロゼロナナ|110 ヒャクジュウ|1001 センイチ|3333 サンゼンサンビャクサンジュウサン
"""
COUNTED = """
1本 イッポン|2本 ニホン|3本 サンボン|4本 ヨンホン|5本 ゴホン|6本 ロッポン|7本 ナナホン|8本 ハッポン
9本 キュウホン|10本 ジュッポン|11本 ジュウイッポン|20本 ニジュッポン|100本 ヒャッポン|1000本 センボン
1匹 イッピキ|3匹 サンビキ|6匹 ロッピキ|8匹 ハッピキ|10匹 ジュッピキ|1杯 イッパイ|3杯 サンバイ
4杯 ヨンハイ|1分 イップン|2分 ニフン|3分 サンプン|4分 ヨンプン|5分 ゴフン|6分 ロップン|8分 ハップン
10分 ジュップン|15分 ジュウゴフン|30分 サンジュップン|1回 イッカイ|3回 サンカイ|6回 ロッカイ
8回 ハッカイ|10回 ジュッカイ|1個 イッコ|5個 ゴコ|6個 ロッコ|1階 イッカイ|3階 サンガイ|1冊 イッサツ
8冊 ハッサツ|10冊 ジュッサツ|1歳 イッサイ|6歳 ロクサイ|8歳 ハッサイ|20歳 ハタチ|21歳 ニジュウイッサイ
1週間 イッシュウカン|2週間 ニシュウカン|1足 イッソク|3足 サンゾク|1頭 イットウ|1点 イッテン
10点 ジュッテン|1人 ヒトリ|2人 フタリ|3人 サンニン|4人 ヨニン|7人 ナナニン|21人 ニジュウイチニン
100人 ヒャクニン|1年 イチネン|4年 ヨネン|9年 キュウネン|1877年 センハッピャクナナジュウナナネン
2024年 ニセンニジュウヨネン|1月 イチガツ|4月 シガツ|7月 シチガツ|9月 クガツ|12月 ジュウニガツ
2日 フツカ|3日 ミッカ|4日 ヨッカ|5日 イツカ|6日 ムイカ|7日 ナノカ|8日 ヨウカ|9日 ココノカ|10日 トオカ
11日 ジュウイチニチ|14日 ジュウヨッカ|17日 ジュウナナニチ|19日 ジュウクニチ|20日 ハツカ|24日 ニジュウヨッカ
1日 イチニチ|1時 イチジ|4時 ヨジ|7時 シチジ|9時 クジ|3時間 サンジカン|4時間 ヨジカン|1つ ヒトツ
2つ フタツ|3つ ミッツ|8つ ヤッツ|10つ トオ|100円 ヒャクエン|4円 ヨエン|3000円 サンゼンエン
1,000円 センエン|1%  イチパーセント|10% ジュッパーセント|50% ゴジュッパーセント|100% ヒャクパーセント
10パーセント ジュッパーセント|3.5% サンテンゴパーセント|1ヶ月 イッカゲツ|6ヶ月 ロッカゲツ
10か月 ジュッカゲツ|1服 イップク|1秒 イチビョウ|1番 イチバン|3枚 サンマイ|2倍 ニバイ|1度 イチド
3日間 ミッカカン|10日間 トオカカン|1日間 イチニチカン|11日間 ジュウイチニチカン
1台 イチダイ|8台 ハチダイ|1機 イッキ|6機 ロッキ|3巻 サンカン|1巻 イッカン|2脚 ニキャク|1脚 イッキャク
1隻 イッセキ|1章 イッショウ|6章 ロクショウ|8章 ハッショウ|1周 イッシュウ|10周 ジュッシュウ|1勝 イッショウ
3勝 サンショウ|1戦 イッセン|5か国 ゴカコク|1か国 イッカコク|10種類 ジュッシュルイ|3号 サンゴウ|20代 ニジュウダイ
1部 イチブ|1話 イチワ|3両 サンリョウ|1セント イッセント|10セント ジュッセント|5セント ゴセント
20チーム ニジュッチーム|8チーム ハッチーム|1トン イットン|3トン サントン|100カロリー ヒャッカロリー
1分間 イップンカン|3分間 サンプンカン|4分間 ヨンプンカン|5分間 ゴフンカン|10分間 ジュップンカン
200本 ニヒャッポン|300回 サンビャッカイ|600冊 ロッピャッサツ|1200石 センニヒャッコク|250本 ニヒャクゴジュッポン
1粒 ヒトツブ|2粒 フタツブ|3粒 サンツブ
"""
KANJI = """
八百 ハッピャク|三百 サンビャク|六百 ロッピャク|三千 サンゼン|八千 ハッセン|千 セン|二千十九 ニセンジュウキュウ
三万五千 サンマンゴセン|一億 イチオク|十 ジュウ|二十五 ニジュウゴ|一九九〇 センキュウヒャクキュウジュウ
"""
KANJI_COUNTED = """
一 本 イッポン|三 本 サンボン|八 日 ヨウカ|二 人 フタリ|一 人 ヒトリ|四 月 シガツ|十 分 ジュップン
三 匹 サンビキ|三 階 サンガイ|一 つ ヒトツ
"""


def rows(table, width=2):
    return [tuple(cell.split()) for cell in table.replace("\n", "|").split("|") if cell.strip()]


@pytest.mark.parametrize("text, kana", rows(ARABIC) + rows(COUNTED))
def test_arabic_numbers_and_counters(text, kana):
    assert read_arabic(text, 0) == (kana, len(text))


@pytest.mark.parametrize("numeral, kana", rows(KANJI))
def test_kanji_numerals(numeral, kana):
    assert read_kanji_number(numeral) == kana


@pytest.mark.parametrize("numeral, counter, kana", rows(KANJI_COUNTED))
def test_kanji_numerals_with_counters(numeral, counter, kana):
    assert read_kanji_number(numeral, counter) == kana


def test_not_numerals():
    assert kanji_number_value("一緒") is None and kanji_number_value("") is None
    assert read_kanji_number("万万") is None


def test_fractions():
    assert read_arabic("3分の1", 0) == ("サンブン", 2) and read_arabic("4分の3", 0) == ("ヨンブン", 2)


@pytest.mark.parametrize("text, kana", [
    ("486-2435", "ヨンハチロク、ニーヨンサンゴー"), ("03-1234-5678", "ゼロサン、イチニーサンヨン、ゴーロクナナハチ"),
    ("212ー836ー1725", "ニーイチニー、ハチサンロク、イチナナニーゴー"), ("0120-12", "ゼロイチニーゼロ、イチニー"),
])
def test_phone_numbers_digit_by_digit(text, kana):
    assert read_phone_number(text, 0) == (kana, len(text))


@pytest.mark.parametrize("text, at, kana", [
    ("内線214", 2, "ニーイチヨン"), ("市外局番213", 4, "ニーイチサン"), ("電話番号1234", 4, "イチニーサンヨン"),
])
def test_codes_digit_by_digit(text, at, kana):
    assert read_phone_number(text, at) == (kana, len(text))


def test_thousands_separated_by_a_japanese_comma():
    # 、 separates thousands only before a group starting with 0: a list's items (1、2年, 100、200) do not
    assert read_arabic("1、000", 0) == ("セン", 5) and read_arabic("29、002", 0) == ("ニマンキュウセンニ", 6)
    assert read_arabic("1、2", 0) == ("イチ", 1) and read_arabic("100、200", 0) == ("ヒャク", 3)
    assert read_arabic("1、0000", 0) == ("イチ", 1)


def test_not_phone_numbers():
    assert read_phone_number("3-5", 0) is None and read_phone_number("2024", 0) is None
    assert read_phone_number("1990-2000", 0) is None


def test_first_day_after_a_month():
    assert read_arabic("3月1日", 2, after_month=True) == ("ツイタチ", 4)


@pytest.mark.parametrize("spelled, pronounced", [
    ("ジュウ", "ジュー"), ("ヨウカ", "ヨーカ"), ("トオカ", "トーカ"), ("キュウ", "キュー"), ("レイ", "レー"),
    ("イチ", "イチ"), ("サンビャク", "サンビャク"),
])
def test_said(spelled, pronounced):
    assert said(spelled) == pronounced


@pytest.mark.parametrize("text, kana", [
    ("DNA", "ディーエヌエー"), ("NHKで", "エヌエイチケーデ"), ("A", "エー"), ("3～5個", "サンカラゴコ"),
    ("1877年", "センハッピャクナナジューナナネン"), ("２０２４年３月１日", "ニセンニジューヨネンサンガツツイタチ"),
    ("A&B", "エーアンドビー"), ("1+1=2", "イチプラスイチイコールニ"), ("30℃", "サンジュード"),
    # 後 after a span of time is ゴ
    ("2時間後", "ニジカンゴ"), ("3日後", "ミッカゴ"), ("6ヶ月後", "ロッカゲツゴ"), ("10分後", "ジュップンゴ"),
])
def test_read_aloud_in_text(text, kana):
    assert read_text(text, mecab="/nonexistent/mecab").kana == kana


def test_spelling_mode_keeps_numbers_spelled():
    assert read_text("10本", options=Options(spelling=True)).kana == "ジュッポン"
    assert read_text("20", options=Options(spelling=True)).kana == "ニジュウ"


def test_lowercase_latin_that_is_not_romaji_is_spelled_out_with_a_warning():
    r = read_text("iPhone", mecab="/nonexistent/mecab")
    assert r.kana == "アイピーエイチオーエヌイー" and r.warnings[0].word == "iPhone"


@needs_mecab
@pytest.mark.parametrize("text, kana", [
    ("八百屋", "ヤオヤ"),                  # a word, not a number: the dictionary's reading stays
    ("八百", "ハッピャク"), ("一本", "イッポン"), ("二人", "フタリ"), ("八日", "ヨーカ"), ("一人", "ヒトリ"),
    ("四月", "シガツ"), ("一緒に", "イッショニ"), ("日曜日に", "ニチヨービニ"), ("三分の一", "サンブンノイチ"), ("十分に", "ジューブンニ"), ("十分後", "ジュップンゴ"),
    ("第一次", "ダイイチジ"), ("日本語", "ニホンゴ"), ("何も", "ナニモ"), ("何の", "ナンノ"),
    # words whose numerals count nothing, and kanji dates UniDic takes for surnames (ワタヌキ)
    ("三日月が出た", "ミカヅキガデタ"), ("二人三脚", "ニニンサンキャク"), ("一石二鳥", "イッセキニチョー"),
    ("三日間", "ミッカカン"), ("四月一日", "シガツツイタチ"), ("八月一日に", "ハチガツツイタチニ"),
    ("三つ子の中で", "ミツゴノナカデ"), ("もらった五十銭を", "モラッタゴジュッセンオ"),  # 十 geminates ジュッ
])
def test_kanji_numbers_in_sentences(text, kana):
    assert read_text(text).kana == kana
