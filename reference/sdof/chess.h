// The chess tutor's rules (thesis §6.5.2, Fig. 6.5 c/e: the chessmen that threaten or cover
// the knight on e3 are sharp, the others blurred): a position read from FEN (Forsyth-Edwards
// Notation, all six fields) and a small attack generator. Full legal move generation is not
// needed: a piece on square s is threatened by the opponent's pieces that attack s and covered
// by its own pieces that attack (defend) s.
//
// Attacks: a pawn attacks the two squares diagonally ahead of it (its captures; en passant is
// a capture of the pawn that just moved two squares, not an attack on a square, and is left
// out), a knight its eight jumps, a king its eight neighbours, bishops, rooks and queens along
// their lines up to and including the first occupied square (blocking). Pins do not remove an
// attack: a pinned piece still covers and threatens (the tutor shows the relation on the board).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace fcv::sdof::chess {

enum class Colour { White, Black };
enum class Kind { Pawn, Knight, Bishop, Rook, Queen, King };

struct Piece {
  Kind kind = Kind::Pawn;
  Colour colour = Colour::White;
  bool operator==(const Piece&) const = default;
};

// Squares 0..63: index = file + 8 * rank, a1 = 0, h1 = 7, a8 = 56.
using Square = int;
inline int file_of(Square s) { return s % 8; }
inline int rank_of(Square s) { return s / 8; }
std::string square_name(Square s);  // "e3"
// "e3" -> 20; std::nullopt for anything else.
std::optional<Square> parse_square(const std::string& name);

struct Castling {
  bool white_king_side = false, white_queen_side = false, black_king_side = false, black_queen_side = false;
  bool operator==(const Castling&) const = default;
};

struct Position {
  std::array<std::optional<Piece>, 64> board{};
  Colour side_to_move = Colour::White;
  Castling castling;
  std::optional<Square> en_passant;  // the square passed over, rank 3 or 6
  int halfmove_clock = 0;            // since the last capture or pawn move
  int fullmove_number = 1;
};

// FEN: "<placement> <side> <castling> <en passant> <halfmove> <fullmove>". An unreadable FEN
// throws InputError("<where>: FEN field N (<name>): expected ..., got ...").
Position parse_fen(const std::string& fen, const std::string& where);
inline constexpr const char* kStartFen = "rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1";
// The thesis' example (Fig. 6.5 c/e) in a position made for it (scenes/sdof/chess_*.json): the
// white knight on e3 is defended by the pawns d2 and f2 and the rook e1 (the queen c1 is
// blocked by d2) and attacked by the rook e8, the bishop b6 (which pins it to the king g1), the
// knight d5 and the pawn f4 (the queen a7 is blocked by the bishop).
inline constexpr const char* kKnightOnE3Fen = "4r1k1/q7/1b6/3n4/5p2/4N3/3P1PPP/2Q1R1K1 w - - 0 1";

// The squares of the pieces of `by` that attack `target`, ascending.
std::vector<Square> attackers(const Position& p, Square target, Colour by);
// Every square that at least one piece of `by` attacks, ascending.
std::vector<Square> attacked_squares(const Position& p, Colour by);

// For the piece on `square`: the opponent's pieces attacking it, and its own pieces defending it.
enum class Relation { Threatening, Covering };
std::vector<Square> related_pieces(const Position& p, Square square, Relation relation);

// The piece's FEN letter (white upper case) and its Unicode chess symbol as UTF-8 (U+2654 white
// king .. U+265F black pawn); `solid` gives the black (filled) symbol for either colour.
char fen_letter(const Piece& piece);
std::string symbol_utf8(const Piece& piece, bool solid = false);

}  // namespace fcv::sdof::chess
