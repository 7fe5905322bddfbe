"""hyojo.core.speech.word_readings: MeCab's words corrected to be read as said (rendaku, numerals
between words, context readings), checked through read_text with UniDic, spelled and said."""
import shutil

import pytest

from hyojo.core.speech.dictionary import BY_NAME
from hyojo.core.speech.kana import Options, read_text

needs_unidic = pytest.mark.skipif(shutil.which("mecab") is None or not BY_NAME["unidic"].installed(),
                                  reason="needs mecab and unidic-mecab")


@needs_unidic
@pytest.mark.parametrize("text, spelled, said", [
    # a compound's voiced form (川 ガワ) is unvoiced where nothing precedes it to compound with
    ("川に落ちた", "カワニオチタ", "カワニオチタ"), ("小川", "オガワ", "オガワ"), ("その川を", "ソノカワオ", "ソノカワオ"),
    # ... and ヅ, which the pronunciation says ズ, unvoices to ツ as spelled (作り UniDic ヅクリ, not スクリ)
    ("簡素な作りの荷車", "カンソナツクリノニグルマ", "カンソナツクリノニグルマ"),
    # rendaku: a native noun cut off its compound is voiced (UniDic's iType), unless it already has
    # a voiced obstruent (Lyman's law: 手鏡 テカガミ)
    ("貯金箱に入れた", "チョキンバコニイレタ", "チョキンバコニイレタ"), ("誕生日", "タンジョウビ", "タンジョービ"),
    ("土砂降りの雨", "ドシャブリノアメ", "ドシャブリノアメ"), ("手鏡", "テカガミ", "テカガミ"),
    ("保険会社は", "ホケンガイシャワ", "ホケンガイシャワ"), ("研究所で", "ケンキュウジョデ", "ケンキュージョデ"),
    ("事務所", "ジムショ", "ジムショ"), ("裁判所", "サイバンショ", "サイバンショ"),
    ("労働者", "ロウドウシャ", "ロードーシャ"), ("子供達", "コドモタチ", "コドモタチ"),
    # context readings: 後に opening a sentence, 山 after a name; 明日 is アシタ as said
    ("後に王になった", "ノチニオウニナッタ", "ノチニオーニナッタ"), ("その後に", "ソノアトニ", "ソノアトニ"),
    ("エベレスト山に登る", "エベレストサンニノボル", "エベレストサンニノボル"), ("山に登る", "ヤマニノボル", "ヤマニノボル"),
    ("明日は晴れ", "アスワハレ", "アシタワハレ"),
    # 一 before k s t h geminates, h becoming p (numbers.py does the counters)
    ("一酸化炭素", "イッサンカタンソ", "イッサンカタンソ"), ("一歩", "イッポ", "イッポ"),
    ("二十一世紀", "ニジュウイッセイキ", "ニジューイッセーキ"), ("一部", "イチブ", "イチブ"), ("一番", "イチバン", "イチバン"),
    # お + native words, family words before さん, 何時 the hour but 何時か いつか, 今日では nowadays
    ("御急ぎで", "オイソギデ", "オイソギデ"), ("御社", "オンシャ", "オンシャ"), ("御茶を", "オチャオ", "オチャオ"), ("御自由に", "ゴジユウニ", "ゴジユーニ"), ("お母さんは", "オカアサンワ", "オカアサンワ"),
    ("何時ですか", "ナンジデスカ", "ナンジデスカ"), ("何時か", "イツカ", "イツカ"), ("今日では", "コンニチデワ", "コンニチデワ"),
    ("今日は", "キョウワ", "キョーワ"), ("他に道も", "ホカニミチモ", "ホカニミチモ"),
    ("私は", "ワタクシワ", "ワタシワ"), ("私どもとして", "ワタクシドモトシテ", "ワタクシドモトシテ"),
    # 描く: かく for a picture, えがく otherwise
    ("絵を描いている", "エオカイテイル", "エオカイテイル"), ("死を描いた", "シオエガイタ", "シオエガイタ"),
    # 中 throughout a place or a time, during an activity
    ("世界中で", "セカイジュウデ", "セカイジューデ"), ("一日中", "イチニチジュウ", "イチニチジュー"),
    ("会議中", "カイギチュウ", "カイギチュー"), ("一晩泊まる", "ヒトバントマル", "ヒトバントマル"),
    ("日本国内", "ニホンコクナイ", "ニホンコクナイ"),
    # rendaku after a kanji stem with its okurigana (思い|通り, 出入り|口) or a word in kana
    ("思い通りにする", "オモイドオリニスル", "オモイドーリニスル"), ("出入り口は", "デイリグチワ", "デイリグチワ"),
    ("けんか腰で", "ケンカゴシデ", "ケンカゴシデ"), ("いいとこ取り", "イイトコドリ", "イートコドリ"),
    ("ビニール袋に", "ビニールブクロニ", "ビニールブクロニ"), ("パシフィック通り", "パシフィックドオリ", "パシフィックドーリ"),
    # 気に入る is キニイル; 入る alone stays ハイル
    ("気に入っている", "キニイッテイル", "キニイッテイル"), ("部屋に入る", "ヘヤニハイル", "ヘヤニハイル"),
    # 何 ending a phrase is ナニ, before a counter or の ナン
    ("会って何。", "アッテナニ。", "アッテナニ。"), ("何、彼に", "ナニ、カレニ", "ナニ、カレニ"), ("何の本", "ナンノホン", "ナンノホン"),
    # 何より, and the readings of today: 出生 シュッセイ, 早急 ソウキュウ (as said; spelled as UniDic)
    ("何よりも", "ナニヨリモ", "ナニヨリモ"), ("出生率", "シュッショウリツ", "シュッセーリツ"),
    ("早急に", "サッキュウニ", "ソーキューニ"),
    # 間 after a verb is "while", アイダ, but 間もない and あっという間 stay マ
    ("いない間に", "イナイアイダニ", "イナイアイダニ"), ("締める間", "シメルアイダ", "シメルアイダ"),
    # 時計 voices after a noun, not after a prefix; an ordinal's 一 does not geminate; 不気味 ブ; 五分五分 四六時中
    ("腕時計", "ウデドケイ", "ウデドケー"), ("反時計回り", "ハントケイマワリ", "ハントケーマワリ"),
    ("第一主題", "ダイイチシュダイ", "ダイイチシュダイ"), ("五分五分で", "ゴブゴブデ", "ゴブゴブデ"),
    ("不気味に", "ブキミニ", "ブキミニ"), ("不器用だ", "ブキヨウダ", "ブキヨーダ"), ("不便", "フベン", "フベン"),
    ("四六時中", "シロクジチュウ", "シロクジチュー"), ("第一人者", "ダイイチニンシャ", "ダイイチニンシャ"),
    ("四つ葉の", "ヨツバノ", "ヨツバノ"), ("一か八か", "イチカバチカ", "イチカバチカ"), ("あなた方は", "アナタガタワ", "アナタガタワ"),
    ("この方は", "コノカタワ", "コノカタワ"),
    # 種 実 風 standing free are タネ ミ カゼ, bound シュ ジツ フウ; 通っ after が passes (トオッ), after に commutes
    ("まいた種は", "マイタタネワ", "マイタタネワ"), ("その種の本", "ソノシュノホン", "ソノシュノホン"),
    ("実を結んだ", "ミオムスンダ", "ミオムスンダ"), ("実は", "ジツワ", "ジツワ"), ("実を言うと", "ジツオユウト", "ジツオユート"),
    ("実に", "ジツニ", "ジツニ"), ("風に乗って", "カゼニノッテ", "カゼニノッテ"), ("和風の", "ワフウノ", "ワフーノ"), ("道が通っている", "ミチガトオッテイル", "ミチガトオッテイル"),
    ("学校に通っている", "ガッコウニカヨッテイル", "ガッコーニカヨッテイル"),
    # 数 (a few) leaves a counter in h as it is
    ("数分間", "スウフンカン", "スーフンカン"), ("数本の", "スウホンノ", "スーホンノ"), ("数回", "スウカイ", "スーカイ"),
    ("感じる間もない", "カンジルマモナイ", "カンジルマモナイ"), ("あっと言う間に", "アットイウマニ", "アットユーマニ"),
])
def test_corrected_readings(text, spelled, said):
    assert read_text(text, options=Options(spelling=True)).kana == spelled
    assert read_text(text).kana == said
